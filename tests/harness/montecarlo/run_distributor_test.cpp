// RunMonteCarlo with a distributor (run_distributor.h), as rank 0 of an MPI
// job runs it: a stand-in for the other ranks, on a thread, computes the runs
// it claims with MonteCarloRun and hands each back through the journal
// record's text, as the MPI ranks do. The outputs are the bytes of a run
// without it; a failed process stops the study with DistributedError, every
// run that came back journaled, and --resume completes it to the same bytes.
#include "geoloc/harness/montecarlo/run_distributor.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>

#include "geoloc/harness/montecarlo/monte_carlo.h"
#include "geoloc/harness/montecarlo/monte_carlo_run.h"
#include "geoloc/harness/montecarlo/run_journal.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::harness {
namespace {

namespace fs = std::filesystem;

// The other processes, in this one: claims runs while the local threads do,
// and fails after `fail_after` runs when that is >= 0.
class StandInRanks : public RunDistributor {
 public:
  StandInRanks(const scenes::Scenario& scenario, const MonteCarloOptions& options, int fail_after)
      : run_(scenario, options), fail_after_(fail_after) {}
  void Serve(int, const RunQueue& queue) override {
    for (int i = queue.claim(); i >= 0; i = queue.claim()) {
      if (fail_after_ >= 0 && computed_ >= fail_after_) {
        queue.halt();
        throw DistributedError("rank 1 failed: a test's failure; it held run(s) " +
                               std::to_string(i));
      }
      // Over the wire: the record's text, as rank 0 receives it.
      const std::string text = ToJson(run_(i)).dump();
      queue.deliver(RunRecordFromJson(nlohmann::json::parse(text)));
      ++computed_;
    }
  }
  int computed() const { return computed_; }

 private:
  MonteCarloRun run_;
  int fail_after_;
  std::atomic<int> computed_{0};
};

scenes::Scenario Overflight() {
  return scenes::LoadScenario(std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/overflight.yaml",
                              {"estimator.methods=[usual,paper,joint]"});
}

MonteCarloOptions Options(int threads) {
  MonteCarloOptions o;
  o.runs = 60;
  o.seed = 7;
  o.threads = threads;
  return o;
}

std::string Bytes(const MonteCarloResult& r, const scenes::Scenario& s) {
  return ToJson(r, s).dump(2) + "\n" + RunsCsv(r);
}

TEST(RunDistributor, SharedRunsGiveTheBytesOfOneProcess) {
  const scenes::Scenario scenario = Overflight();
  const std::string alone = Bytes(RunMonteCarlo(scenario, Options(1)), scenario);
  for (int threads : {1, 2}) {
    MonteCarloOptions o = Options(threads);
    StandInRanks ranks(scenario, o, -1);
    o.distributor = &ranks;
    const MonteCarloResult shared = RunMonteCarlo(scenario, o);
    EXPECT_EQ(Bytes(shared, scenario), alone) << threads << " local thread(s)";
    EXPECT_GT(ranks.computed(), 0) << "the stand-in computed no run";
    EXPECT_LT(ranks.computed(), o.runs) << "the local threads computed no run";
    EXPECT_EQ(shared.runs_computed, o.runs);
  }
}

TEST(RunDistributor, AFailedProcessStopsTheStudyAndResumeCompletesIt) {
  const scenes::Scenario scenario = Overflight();
  const std::string alone = Bytes(RunMonteCarlo(scenario, Options(1)), scenario);
  const std::string journal =
      (fs::temp_directory_path() / ("geoloc_distributor_" + std::to_string(::getpid()))).string();
  fs::remove(journal);
  MonteCarloOptions o = Options(1);
  o.journal_path = journal;
  o.study = {{"test", "distributor"}};
  StandInRanks ranks(scenario, o, 3);
  o.distributor = &ranks;
  try {
    RunMonteCarlo(scenario, o);
    FAIL() << "no DistributedError";
  } catch (const DistributedError& e) {
    EXPECT_NE(std::string(e.what()).find("rank 1 failed"), std::string::npos) << e.what();
  }
  // Every run that finished, here or there, is journaled (a line each).
  std::ifstream in(journal);
  int lines = 0;
  for (std::string line; std::getline(in, line);) ++lines;
  EXPECT_GE(lines - 1, 3) << "the stand-in's 3 runs are not all journaled";
  EXPECT_LT(lines - 1, o.runs);

  MonteCarloOptions again = Options(2);
  again.journal_path = journal;
  again.study = o.study;
  again.resume = true;
  const MonteCarloResult resumed = RunMonteCarlo(scenario, again);
  EXPECT_EQ(resumed.runs_resumed, lines - 1);
  EXPECT_EQ(Bytes(resumed, scenario), alone);
  fs::remove(journal);
}

}  // namespace
}  // namespace geoloc::harness
