// The study journal: records read back bit for bit, torn and damaged lines
// dropped, another study's journal refused, and a Monte Carlo stopped part
// way and resumed gives byte-identical outputs without recomputing a run.
#include "geoloc/harness/montecarlo/run_journal.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "geoloc/harness/imaging/linked_imaging.h"
#include "geoloc/harness/io/atomic_file.h"
#include "geoloc/harness/montecarlo/monte_carlo.h"
#include "geoloc/harness/sources/imaging_module.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::harness {
namespace {

namespace fs = std::filesystem;

std::string TempPath(const std::string& name) {
  return (fs::temp_directory_path() / ("geoloc_" + name + "_" + std::to_string(::getpid())))
      .string();
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

TEST(RunRecord, DoublesReadBackBitForBit) {
  RunRecord r;
  r.run_index = 42;
  r.result.goi_bearings = 7;
  MethodResult m;
  m.name = "paper";
  m.ok = true;
  m.calibrates = true;
  const double odd[] = {0.1,
                        -0.0,
                        std::numeric_limits<double>::denorm_min(),
                        std::numeric_limits<double>::max(),
                        1.0 / 3.0,
                        std::nan(""),
                        HUGE_VAL,
                        -HUGE_VAL};
  for (double v : odd) r.result.calibration.h_trace_m.push_back(v);
  m.nees = std::nan("");
  m.h_error_m = -0.0;
  m.target_error_ned_m = Eigen::Vector3d(1e-300, 2.0 / 7.0, -HUGE_VAL);
  r.result.methods.push_back(m);
  r.detection.misses["goi/not_detected"] = 3;
  r.detection.error_px.rms = 0.07812345678901234;

  const RunRecord back = RunRecordFromJson(nlohmann::json::parse(ToJson(r).dump()));
  EXPECT_EQ(back.run_index, 42u);
  EXPECT_EQ(back.result.goi_bearings, 7);
  ASSERT_EQ(back.result.calibration.h_trace_m.size(), std::size(odd));
  for (size_t i = 0; i < std::size(odd); ++i) {
    EXPECT_TRUE(SameBits(back.result.calibration.h_trace_m[i], odd[i])) << i;
  }
  const MethodResult& b = back.result.methods.at(0);
  EXPECT_TRUE(std::isnan(b.nees));
  EXPECT_TRUE(SameBits(b.h_error_m, -0.0));
  for (int k = 0; k < 3; ++k)
    EXPECT_TRUE(SameBits(b.target_error_ned_m[k], m.target_error_ned_m[k]));
  EXPECT_EQ(back.detection.misses.at("goi/not_detected"), 3);
  EXPECT_TRUE(SameBits(back.detection.error_px.rms, r.detection.error_px.rms));
  EXPECT_FALSE(b.capped);
}

// A capped solve is part of the record (a resumed study counts it again);
// a record written before the key existed reads as not capped.
TEST(RunRecord, CappedReadsBack) {
  RunRecord r;
  MethodResult m;
  m.name = "joint";
  m.ok = true;
  m.capped = true;
  r.result.methods.push_back(m);
  nlohmann::json j = ToJson(r);
  EXPECT_TRUE(RunRecordFromJson(nlohmann::json::parse(j.dump())).result.methods.at(0).capped);
  j["methods"][0].erase("capped");
  EXPECT_FALSE(RunRecordFromJson(j).result.methods.at(0).capped);
}

TEST(RunJournal, TornAndDamagedRecordsAreDroppedAndAnotherStudyRefused) {
  const std::string path = TempPath("journal");
  fs::remove(path);
  const nlohmann::json study = {{"seed", 1}};
  {
    RunJournal j(path, study, false);
    for (std::uint64_t i = 0; i < 3; ++i) {
      RunRecord r;
      r.run_index = i;
      r.result.goi_bearings = static_cast<int>(10 + i);
      j.Append(r);
    }
  }
  // Damage record 1 (a flipped digit keeps the JSON valid, fails the CRC)
  // and tear a fourth record in half, as a kill mid-write would.
  std::string text;
  {
    std::ifstream in(path);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  const size_t at = text.find("\"goi_bearings\":11");
  ASSERT_NE(at, std::string::npos);
  text[at + 16] = '9';
  text += "{\"run\":3,\"goi_bear";
  std::ofstream(path, std::ios::trunc) << text;

  EXPECT_THROW(RunJournal(path, study, false), OutputPathError);  // exists: needs --resume
  EXPECT_THROW(RunJournal(path, nlohmann::json{{"seed", 2}}, true), OutputPathError);
  {
    RunJournal j(path, study, true);
    EXPECT_EQ(j.loaded().size(), 2u);
    EXPECT_EQ(j.loaded().count(1), 0u);
    EXPECT_EQ(j.dropped_records(), 2);
    RunRecord r;
    r.run_index = 1;
    r.result.goi_bearings = 11;
    j.Append(r);  // after the cut: no torn line before it
  }
  RunJournal j(path, study, true);
  EXPECT_EQ(j.loaded().size(), 3u);
  EXPECT_EQ(j.loaded().at(1).result.goi_bearings, 11);
  EXPECT_EQ(j.dropped_records(), 1);  // the damaged line stays, and is dropped again
  j.Remove();
  EXPECT_FALSE(fs::exists(path));
}

// Stops a Monte Carlo once `after` runs have finished (as SIGINT does).
MonteCarloResult RunUntil(const scenes::Scenario& s, MonteCarloOptions o, int after,
                          std::atomic<bool>* stop) {
  o.stop = stop;
  o.on_run = [after, stop](int done) {
    if (after > 0 && done >= after) stop->store(true);
  };
  return RunMonteCarlo(s, o);
}

TEST(MonteCarloResume, StoppedAndResumedGivesTheSameBytesAndNoRunTwice) {
  const scenes::Scenario s =
      scenes::LoadScenario(std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/loiter.yaml");
  MonteCarloOptions o;
  o.runs = 24;
  o.threads = 2;
  o.study = {{"test", "resume"}};
  std::atomic<bool> never{false};
  const MonteCarloResult whole = RunUntil(s, o, 0, &never);
  ASSERT_FALSE(whole.interrupted);

  o.journal_path = TempPath("mc_journal");
  fs::remove(o.journal_path);
  int computed = 0;
  MonteCarloResult last;
  for (int stop_after : {5, 13, 0}) {  // two interruptions, then to the end
    std::atomic<bool> stop{false};
    last = RunUntil(s, o, stop_after, &stop);
    computed += last.runs_computed;
    o.resume = true;
    if (stop_after > 0) {
      EXPECT_TRUE(last.interrupted);
      EXPECT_LT(last.runs_finished, o.runs);
    }
  }
  ASSERT_FALSE(last.interrupted);
  EXPECT_EQ(computed, o.runs);  // every run computed exactly once
  EXPECT_GT(last.runs_resumed, 0);
  EXPECT_EQ(ToJson(last, s).dump(2), ToJson(whole, s).dump(2));
  EXPECT_EQ(RunsCsv(last), RunsCsv(whole));
  fs::remove(o.journal_path);
}

// A rendered study's journal names the region it traced: the default
// region of rendered studies changed from full frames to tag windows, and
// a journal of one is not resumed by the other.
TEST(MonteCarloResume, RenderedJournalOfAnotherRegionIsRefused) {
  ProvideImagingModule(&LinkedImagingModule());  // the test links the image pipeline
  const std::string path = std::string(GEOLOC_SOURCE_DIR) + "/scenes/tags/overflight_tags.yaml";
  MonteCarloOptions o;
  o.runs = 1;
  o.mode = SourceMode::kRendered;
  o.study = {{"test", "region"}};
  o.journal_path = TempPath("mc_region_journal");
  fs::remove(o.journal_path);
  RunMonteCarlo(scenes::LoadScenario(path, {"render.region=tags", "render.spp=1"}), o);
  o.resume = true;
  const MonteCarloResult again =
      RunMonteCarlo(scenes::LoadScenario(path, {"render.region=tags", "render.spp=1"}), o);
  EXPECT_EQ(again.runs_resumed, 1);
  try {
    RunMonteCarlo(scenes::LoadScenario(path, {"render.region=full", "render.spp=1"}), o);
    ADD_FAILURE() << "a tags journal was resumed with full frames";
  } catch (const OutputPathError& e) {
    EXPECT_NE(std::string(e.what()).find("belongs to another study"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("\"render_region\":\"tags\""), std::string::npos)
        << e.what();
  }
  fs::remove(o.journal_path);
}

TEST(MonteCarloFailures, AThrowingRunIsCountedNotFatal) {
  // A scenario built in code skips the loader's checks; an invalid camera
  // makes every run throw inside the worker threads. Each is counted by
  // cause with its run index and seed, and the study ends normally (before,
  // an exception in a pool thread ended in std::terminate).
  scenes::Scenario s =
      scenes::LoadScenario(std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/overflight.yaml");
  s.camera.intrinsics.width_px = 0;
  MonteCarloOptions o;
  o.runs = 3;
  o.threads = 2;
  const MonteCarloResult r = RunMonteCarlo(s, o);
  EXPECT_FALSE(r.interrupted);
  EXPECT_EQ(r.run_failures.at("internal_error"), 3);
  ASSERT_EQ(r.run_failure_messages.size(), 3u);
  EXPECT_NE(r.run_failure_messages[1].find("run 1 (seed 1)"), std::string::npos);
  EXPECT_NE(r.run_failure_messages[1].find("width_px must be > 0"), std::string::npos);
  EXPECT_EQ(ToJson(r, s)["runs_failed"]["count"], 3);
}

TEST(MonteCarloFailures, RenderedWithoutAWorldFailsBeforeAnyRun) {
  const scenes::Scenario s =
      scenes::LoadScenario(std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/overflight.yaml");
  MonteCarloOptions o;
  o.runs = 3;
  o.mode = SourceMode::kRendered;
  try {
    RunMonteCarlo(s, o);
    FAIL() << "expected InputError";
  } catch (const scenes::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("needs a `world:` block"), std::string::npos);
  }
}

TEST(MonteCarloOptions, CheckedAtTheEntryPoint) {
  const scenes::Scenario s =
      scenes::LoadScenario(std::string(GEOLOC_SOURCE_DIR) + "/scenes/paper/overflight.yaml");
  MonteCarloOptions o;
  o.runs = 0;
  EXPECT_THROW(RunMonteCarlo(s, o), scenes::InputError);
}

}  // namespace
}  // namespace geoloc::harness
