#include "study_command.h"

#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <set>

#include "exit_codes.h"
#include "geoloc/harness/io/atomic_file.h"
#include "geoloc/harness/montecarlo/monte_carlo_run.h"
#include "geoloc/harness/study/study_report.h"
#include "geoloc/scenes/camera_pose.h"
#include "geoloc/scenes/scenario_loader.h"
#include "geoloc/scenes/scenario_path.h"
#include "geoloc/version.h"
#include "interrupt.h"
#include "study_progress.h"
#include "study_session.h"

namespace geoloc::app {

void AddStudyOptions(CLI::App* cmd, StudyArgs* args) {
  cmd->add_option("scenario", args->scenario_path, "Scenario YAML file")->required();
  cmd->add_option("--out", args->out_dir,
                  "Directory of the outputs (written whole at the end); required unless --plan");
  cmd->add_option("--runs", args->options.runs, "Monte Carlo runs of every point")
      ->check(CLI::Range(1, harness::kMaxMonteCarloRuns))
      ->capture_default_str();
  cmd->add_option("--seed", args->options.seed,
                  "Base seed; run i of every point draws from (seed, i)")
      ->check(NonNegativeInteger())
      ->capture_default_str();
  cmd->add_option("--threads", args->options.threads, "Worker threads (0 = all cores)")
      ->check(CLI::Range(0, 1024))
      ->capture_default_str();
  cmd->add_option("--mode", args->mode,
                  "synthetic (analytic projection + pixel noise) or rendered (render + AprilTag)")
      ->check(CLI::IsMember({"synthetic", "rendered"}))
      ->capture_default_str();
  cmd->add_option("--journal", args->journal_dir,
                  "Journal directory of finished points and runs (default: OUT.journal)");
  cmd->add_flag("--resume", args->resume,
                "Continue an interrupted study from its journal: finished points are kept");
  cmd->add_flag("--no-journal", args->no_journal, "Keep no journal (an interrupt loses the study)");
  cmd->add_flag("--plan", args->plan,
                "Check every point's scenario and list the points; run nothing, write nothing");
  args->overrides.AddTo(cmd);
}

harness::StudyProvenance Provenance() { return {kVersion, kSourceRevision, CommandLine()}; }

std::string StudyReport(const harness::StudyResult& r, const nlohmann::json& study) {
  harness::RepresentativeRun run;
  try {
    const std::vector<scenes::Scenario> scenarios =
        harness::LoadStudyPoints(r.scenario_path, r.overrides, r.axes, r.points);
    const harness::MonteCarloOptions point = harness::StudyPointOptions(r.options, r.points.at(0));
    harness::RunWatch watch;
    watch.stop = &InterruptFlag();
    std::unique_ptr<ReportRunProgress> progress;
    if (point.mode ==
        harness::SourceMode::kRendered) {  // minutes at large frames; a synthetic run is instant
      progress = std::make_unique<ReportRunProgress>("geoloc " + r.command,
                                                     scenes::FrameCount(scenarios.at(0)));
      watch.on_frame = [&progress](const harness::FrameObservation&) { progress->Frame(); };
    }
    run = harness::RerunStudyRun(scenarios.at(0), point, 0, 0, watch);
  } catch (const harness::RunInterrupted&) {
    throw;                             // the command stops (RunStudyCommand)
  } catch (const std::exception& e) {  // as a Monte Carlo run that throws: reported, not fatal
    run.failure = e.what();
  }
  return harness::StudyReportHtml(study, run);
}

namespace {

// A rank other than 0 of an MPI job: computes the runs of the points rank 0
// hands out (task i: point i), from the same scenario, points and options.
int ServeRuns(const StudyArgs& a, const StudyCommand& c, StudySession& session) {
  return session.Serve(
      [&a, &c] {
        const scenes::Scenario scenario = scenes::LoadScenario(a.scenario_path, a.overrides.All());
        harness::StudyOptions options = a.options;
        options.command = c.name;
        if (const std::string bad = options.Check(); !bad.empty()) {
          throw scenes::InputError(bad);
        }
        const std::vector<harness::StudyPoint> points = c.points(scenario);
        const auto scenarios = std::make_shared<const std::vector<scenes::Scenario>>(
            harness::LoadStudyPoints(a.scenario_path, a.overrides.All(), c.axes, points));
        // Each point's run maker, made when its first run comes (a rendered
        // one loads the image module).
        struct Points {
          std::mutex mutex;
          std::map<int, std::shared_ptr<const harness::MonteCarloRun>> made;
        };
        const auto made = std::make_shared<Points>();
        bool rendered = false;
        for (const harness::StudyPoint& p : points)
          rendered = rendered || p.mode == harness::SourceMode::kRendered;
        RankPlan plan;
        plan.compute = [made, scenarios, points, options](int task, int run) {
          if (task < 0 || static_cast<size_t>(task) >= points.size()) {
            throw std::runtime_error("rank 0 handed out point " + std::to_string(task) + " of " +
                                     std::to_string(points.size()));
          }
          std::shared_ptr<const harness::MonteCarloRun> maker;
          {
            const std::lock_guard<std::mutex> lock(made->mutex);
            std::shared_ptr<const harness::MonteCarloRun>& m = made->made[task];
            if (!m) {
              m = std::make_shared<const harness::MonteCarloRun>(
                  (*scenarios)[task], harness::StudyPointOptions(options, points[task]));
            }
            maker = m;
          }
          return (*maker)(run);
        };
        plan.slots = rendered ? 1 : ResolvedThreads(options.threads);
        return plan;
      },
      InstallInterruptHandler());
}

// The end of a stopped study's message: how to resume it, or that it cannot.
void SayHowToResume(const std::string& journal_dir, bool resumed, const std::string& kept) {
  if (journal_dir.empty()) {
    std::cerr << "no journal was kept, so nothing can be resumed\n";
  } else {
    std::cerr << kept << " in " << journal_dir << "; resume with: " << CommandLine()
              << (resumed ? "" : " --resume") << "\n";
  }
}

}  // namespace

int RunStudyCommand(const StudyArgs& a, const StudyCommand& c) {
  const std::string who = "geoloc " + c.name;
  StudySession session(who);
  if (!session.coordinator()) return ServeRuns(a, c, session);
  const scenes::Scenario scenario = scenes::LoadScenario(a.scenario_path, a.overrides.All());
  harness::StudyOptions options = a.options;
  options.command = c.name;
  options.keep_run_errors = c.keep_run_errors;
  if (const std::string bad = options.Check(); !bad.empty()) {
    std::cerr << who << ": " << bad << "\n";
    return kExitBadInput;
  }
  const std::vector<harness::StudyPoint> points = c.points(scenario);
  if (a.plan) {
    harness::LoadStudyPoints(a.scenario_path, a.overrides.All(), c.axes, points);
    for (size_t i = 0; i < points.size(); ++i) {
      std::cout << "  point " << i << (points[i].label.empty() ? "" : " " + points[i].label) << " ("
                << harness::SourceModeName(points[i].mode) << "):";
      for (const std::string& o : points[i].overrides) std::cout << " " << o;
      std::cout << "\n";
    }
    std::cout << who << ": " << points.size() << " point(s) x " << options.runs
              << " runs = " << points.size() * static_cast<size_t>(options.runs)
              << " runs; every point's scenario loads (nothing was run or written)\n";
    return kExitOk;
  }
  if (a.out_dir.empty()) {
    std::cerr << who << ": --out DIR is required (the directory of the outputs)\n";
    return kExitBadInput;
  }
  // Outputs are claimed before any run: a wrong path fails now, and no
  // output may overwrite an input.
  const std::vector<std::string> inputs = scenes::ScenarioInputPaths(a.scenario_path, scenario);
  harness::RefuseDirectoryHoldingInputs(a.out_dir, inputs, "--out");
  if (!a.no_journal) {
    options.journal_dir = a.journal_dir.empty() ? a.out_dir + ".journal" : a.journal_dir;
    harness::RefuseOverwritingInputs(options.journal_dir, inputs, "--journal");
    harness::RefuseDirectoryHoldingInputs(options.journal_dir, inputs, "--journal");
    if (harness::PathWithin(options.journal_dir, a.out_dir)) {
      throw harness::OutputPathError("--journal " + options.journal_dir + " is inside --out " +
                                     a.out_dir +
                                     ", which the study replaces as a whole; put it elsewhere");
    }
  } else if (a.resume) {
    std::cerr << who << ": --resume needs the journal; drop --no-journal\n";
    return kExitBadInput;
  }
  harness::StagedDirectory staged(a.out_dir, c.marker, "--out");
  options.resume = a.resume;
  options.stop = InstallInterruptHandler();
  options.distributor = session.distributor();
  if (!options.journal_dir.empty()) {  // from here on, Ctrl-C loses nothing
    std::cerr << who << ": journal " << options.journal_dir << (a.resume ? " (resuming)" : "")
              << "\n";
  }
  StudyProgress progress;
  options.on_progress = [&progress](const harness::StudyProgress& p) { progress.Update(p); };
  harness::StudyResult result;
  try {
    result = harness::RunStudy(a.scenario_path, a.overrides.All(), c.axes, points, options);
  } catch (const harness::DistributedError& e) {
    std::cerr << who << ": " << e.what() << "; ";
    SayHowToResume(options.journal_dir, a.resume, "every finished point and run is");
    return kExitRankFailed;
  }
  if (result.journal_dropped > 0) {
    std::cerr << who << ": " << result.journal_dropped
              << " damaged journal record(s) dropped and recomputed\n";
  }
  std::cerr << who << ": computed " << result.runs_computed << " run(s), reused "
            << result.runs_resumed << " run(s) from the journal and " << result.points_reused
            << " finished point(s), in " << result.seconds << " s\n";
  if (result.interrupted) {
    std::cerr << who << ": interrupted after " << result.results.size() << " of " << points.size()
              << " points; ";
    SayHowToResume(options.journal_dir, a.resume, "the finished points and runs are");
    return kExitInterrupted;
  }
  std::vector<std::string> files;
  try {
    files = c.write(result, scenario, staged.staging(), std::cout);
  } catch (const harness::RunInterrupted&) {
    // While report.html's run was computed: --out is left as it was (the
    // staging directory goes), the journal holds every point.
    std::cerr << who << ": interrupted while computing report.html's run; --out " << a.out_dir
              << " was not written; ";
    SayHowToResume(options.journal_dir, a.resume, "every point is");
    return kExitInterrupted;
  }
  staged.Publish();
  std::string names;
  for (const std::string& f : files) names += (names.empty() ? "" : ",") + f;
  std::cout << "wrote " << a.out_dir << "/{" << names << "}\n";
  harness::RemoveStudyJournal(options.journal_dir);  // the outputs hold all it did
  bool any = false;
  for (const harness::PointResult& p : result.results) {
    for (const auto& [name, m] : p.record["figures"].items()) any = any || m["succeeded"] > 0;
  }
  if (!any) {
    std::cerr << who << ": every method failed at every point (see the failures in the JSON)\n";
    return kExitEstimation;
  }
  return kExitOk;
}

}  // namespace geoloc::app
