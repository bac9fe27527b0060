#include "geoloc/harness/montecarlo/monte_carlo_run.h"

#include <gtest/gtest.h>

#include <atomic>
#include <string>

#include "geoloc/harness/study/study_report.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::harness {
namespace {

scenes::Scenario Bundled(const std::string& path) {
  return scenes::LoadScenario(std::string(GEOLOC_SOURCE_DIR) + "/" + path);
}

void ExpectSameMethods(const RunResult& a, const RunResult& b) {
  ASSERT_EQ(a.methods.size(), b.methods.size());
  for (size_t m = 0; m < a.methods.size(); ++m) {
    EXPECT_EQ(a.methods[m].name, b.methods[m].name);
    EXPECT_EQ(a.methods[m].ok, b.methods[m].ok);
    EXPECT_EQ(a.methods[m].target_in_nav, b.methods[m].target_in_nav) << a.methods[m].name;
  }
}

// Watching a run changes nothing of it: the record of the unwatched run,
// bit for bit, with every frame seen and the observations kept.
TEST(MonteCarloRun, AWatchedRunIsTheRun) {
  const scenes::Scenario s = Bundled("scenes/paper/overflight.yaml");
  MonteCarloOptions o;
  o.seed = 3;
  const MonteCarloRun run(s, o);
  Observations kept;
  int frames = 0;
  RunWatch watch;
  watch.observations = &kept;
  watch.on_frame = [&frames](const FrameObservation&) { ++frames; };
  const RunRecord watched = run(4, watch);
  const RunRecord plain = run(4);
  ASSERT_FALSE(watched.failed);
  ExpectSameMethods(watched.result, plain.result);
  EXPECT_EQ(frames, kept.frames_flown);
  EXPECT_EQ(static_cast<int>(kept.frames.size()), kept.frames_flown);
  EXPECT_EQ(static_cast<int>(kept.goi_bearings.size()), watched.result.goi_bearings);
}

// A raised stop flag ends the run after the frame in hand.
TEST(MonteCarloRun, AStopFlagInterruptsAWatchedRun) {
  const scenes::Scenario s = Bundled("scenes/paper/loiter.yaml");
  const MonteCarloRun run(s, MonteCarloOptions{});
  std::atomic<bool> stop{false};
  int frames = 0;
  RunWatch watch;
  watch.stop = &stop;
  watch.on_frame = [&](const FrameObservation&) {
    if (++frames == 5) stop = true;
  };
  EXPECT_THROW(run(0, watch), RunInterrupted);
  EXPECT_EQ(frames, 5);
}

// report.html's run is the study's: with other targets, their shots are
// scored as the Monte Carlo scores them.
TEST(MonteCarloRun, TheReportsRunScoresTheTargetsAsTheStudy) {
  const scenes::Scenario s = Bundled("scenes/tags/targets_tags.yaml");
  ASSERT_FALSE(s.other_targets.empty());
  MonteCarloOptions o;
  o.mode = SourceMode::kSynthetic;
  const RunRecord study = MonteCarloRun(s, o)(1);
  const RepresentativeRun report = RerunStudyRun(s, o, 0, 1);
  ASSERT_TRUE(report.failure.empty()) << report.failure;
  ExpectSameMethods(report.result, study.result);
  ASSERT_EQ(report.result.targets.size(), study.result.targets.size());
  ASSERT_GT(report.result.targets.size(), 1u);
  for (size_t t = 0; t < study.result.targets.size(); ++t) {
    const TargetResult& a = report.result.targets[t];
    const TargetResult& b = study.result.targets[t];
    EXPECT_EQ(a.name, b.name);
    ASSERT_EQ(a.shot.size(), b.shot.size());
    for (size_t m = 0; m < a.shot.size(); ++m) {
      EXPECT_EQ(a.shot[m].target_in_nav, b.shot[m].target_in_nav) << a.name;
    }
  }
  EXPECT_EQ(static_cast<int>(report.observations.frames.size()), report.observations.frames_flown);
}

}  // namespace
}  // namespace geoloc::harness
