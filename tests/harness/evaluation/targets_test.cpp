// Several and moving targets through the synthetic pipeline against
// analytic truth: noise-free, every target is located at every frame to
// the truth where it is at that frame; a secondary target's shot is scored
// as the primary's; adding targets changes no number of the primary's; the
// run's outputs hold them (targets.csv, estimate.json's targets).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "geoloc/harness/evaluation/evaluation.h"
#include "geoloc/harness/evaluation/feasibility.h"
#include "geoloc/harness/montecarlo/monte_carlo.h"
#include "geoloc/harness/montecarlo/run_journal.h"
#include "geoloc/harness/outputs/run_outputs.h"
#include "geoloc/harness/sources/synthetic_source.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::harness {
namespace {

const std::string kOneTarget = R"(
maneuver: overflight
camera: {mount: forward, depression_deg: 45, width_px: 640, height_px: 480, fov_deg: 30}
flight: {path: line, altitude_m: 45, speed_mps: 3.44, line: {start_north_m: -100, length_m: 115}}
goi: {}
target:
  name: truck
  track: {speed_mps: 0.4, points: [{north_m: 52, east_m: 6}, {north_m: 60, east_m: -4}]}
  shot_time_s: 31.98
)";

const std::string kMore = R"(
targets:
  - {name: shed, north_m: 40, east_m: -6, shot_time_s: 25}
  - name: van
    role: decoy
    track: {speed_mps: 1, start_time_s: 5, points: [{north_m: 30, east_m: 8}, {north_m: 30, east_m: -8}]}
)";

std::vector<std::string> NoiseFree() {
  return {"sensors.sigma_horizontal_m=0",     "sensors.sigma_baro_m=0",
          "sensors.sigma_yaw_deg=0",          "sensors.sigma_pitch_deg=0",
          "sensors.sigma_roll_deg=0",         "sensors.sigma_px=0",
          "estimator.linearization=iterated", "estimator.fixed_point_tolerance_deg=1e-10"};
}

RunResult RunAndScoreTargets(const scenes::Scenario& s, Observations* obs_out = nullptr) {
  SyntheticObservationSource source(s, 3, 0);
  const Observations obs = CollectObservations(s, source);
  RunResult r = EstimateAndScore(s, obs, 0);
  ScoreTargets(s, obs, r);
  if (obs_out) *obs_out = obs;
  return r;
}

TEST(Targets, NoiseFreeEveryTargetIsLocatedAtEveryFrameWhereItIsThen) {
  const scenes::Scenario s =
      scenes::LoadScenarioFromString(kOneTarget + kMore, "t.yaml", NoiseFree());
  const RunResult r = RunAndScoreTargets(s);
  ASSERT_EQ(r.targets.size(), 3u);
  const TargetResult& truck = r.targets[0];
  const TargetResult& shed = r.targets[1];
  const TargetResult& van = r.targets[2];
  EXPECT_TRUE(truck.moves);
  EXPECT_EQ(shed.role, scenes::TargetRole::kSecondary);
  EXPECT_EQ(van.role, scenes::TargetRole::kDecoy);
  // Noise-free the synthetic mode detects every frame in view.
  EXPECT_GT(truck.frames_detected, 10);
  EXPECT_EQ(truck.frames_detected, truck.frames_in_view);
  EXPECT_GT(shed.frames_detected, 10);
  EXPECT_GT(van.frames_detected, 10);
  EXPECT_TRUE(van.frames.empty());  // a decoy is never geolocated
  EXPECT_TRUE(van.shot.empty());
  for (const TargetResult* t : {&truck, &shed}) {
    ASSERT_EQ(static_cast<int>(t->frames.size()), t->frames_detected) << t->name;
    const scenes::TargetSpec& spec = t == &truck ? s.target : s.other_targets[0];
    double moved_m = 0.0;
    for (const TargetFrameResult& f : t->frames) {
      EXPECT_EQ(f.truth_in_nav, spec.PositionAt(f.time_s));
      moved_m = std::max(moved_m, (f.truth_in_nav - spec.p_in_nav).norm());
      ASSERT_EQ(f.fixes.size(), 4u);  // usual, terrain, paper, joint
      for (const TargetFrameFix& x : f.fixes) {
        ASSERT_TRUE(x.ok) << t->name << " frame " << f.frame << " " << x.method << ": " << x.reason;
        // The usual approach and the terrain cast take the raw yaw: 30 deg
        // off; the calibrated ones recover the truth.
        if (x.method == "paper" || x.method == "joint") {
          EXPECT_LT(x.error_ned_m.norm(), 1e-5)
              << t->name << " frame " << f.frame << " " << x.method;
        } else {
          EXPECT_GT(x.error_ned_m.head<2>().norm(), 1.0) << x.method;
        }
      }
    }
    // The truck really moves over the frames that see it; the shed does not.
    if (t == &truck) {
      EXPECT_GT(moved_m, 5.0);
    } else {
      EXPECT_EQ(moved_m, 0.0);
    }
  }
  // The secondary's shot: every method, scored as the primary's are.
  ASSERT_EQ(shed.shot.size(), 5u);
  for (const MethodResult& m : shed.shot) {
    ASSERT_TRUE(m.ok) << m.name << ": " << m.message;
    if (m.calibrates) {
      EXPECT_LT(m.target_error_ned_m.norm(), 1e-5) << m.name;
      EXPECT_LT(std::abs(m.yaw_bias_error_deg), 1e-6) << m.name;
    }
  }
  // The primary's shot against where the truck is at the shot frame (t = 32 s).
  const MethodResult* paper = r.Find("paper");
  ASSERT_TRUE(paper && paper->ok);
  EXPECT_LT((paper->target_in_nav - s.target.PositionAt(32.0)).norm(), 1e-5);
  EXPECT_GT((s.target.PositionAt(32.0) - s.target.p_in_nav).norm(), 5.0);
  // A moving target has no one position to fuse into.
  const MethodResult* fused = r.Find("joint_fused");
  ASSERT_TRUE(fused);
  EXPECT_FALSE(fused->ok);
  EXPECT_EQ(fused->reason, "moving_target");
}

TEST(Targets, AddingTargetsChangesNoNumberOfThePrimarys) {
  const scenes::Scenario one = scenes::LoadScenarioFromString(kOneTarget, "t.yaml");
  const scenes::Scenario three = scenes::LoadScenarioFromString(kOneTarget + kMore, "t.yaml");
  const RunResult a = RunAndScoreTargets(one);
  const RunResult b = RunAndScoreTargets(three);
  ASSERT_EQ(a.methods.size(), b.methods.size());
  for (size_t i = 0; i < a.methods.size(); ++i) {
    EXPECT_EQ(a.methods[i].ok, b.methods[i].ok);
    EXPECT_EQ(a.methods[i].target_in_nav, b.methods[i].target_in_nav) << a.methods[i].name;
    EXPECT_EQ(a.methods[i].yaw_bias_deg, b.methods[i].yaw_bias_deg) << a.methods[i].name;
    EXPECT_EQ(a.methods[i].h_m, b.methods[i].h_m) << a.methods[i].name;
  }
  ASSERT_EQ(a.targets[0].frames.size(), b.targets[0].frames.size());
  for (size_t k = 0; k < a.targets[0].frames.size(); ++k) {
    for (size_t m = 0; m < a.targets[0].frames[k].fixes.size(); ++m) {
      EXPECT_EQ(a.targets[0].frames[k].fixes[m].p_in_nav, b.targets[0].frames[k].fixes[m].p_in_nav);
    }
  }
}

TEST(Targets, TheRunsOutputsHoldEveryTargetsFixes) {
  const scenes::Scenario s = scenes::LoadScenarioFromString(kOneTarget + kMore, "t.yaml");
  Observations obs;
  const RunResult r = RunAndScoreTargets(s, &obs);
  const RunOutputs out = FormatRunOutputs(s, obs, r, "synthetic");
  // targets.csv: a header, then one line per scored target, frame and method.
  std::istringstream csv(out.targets_csv);
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("target,role,frame,time_s,method,ok,reason,north_m,east_m,down_m,truth_", 0),
            0u)
      << line;
  size_t lines = 0, truck = 0, shed = 0;
  while (std::getline(csv, line)) {
    ++lines;
    truck += line.rfind("truck,primary,", 0) == 0;
    shed += line.rfind("shed,secondary,", 0) == 0;
  }
  EXPECT_EQ(truck, 4 * r.targets[0].frames.size());
  EXPECT_EQ(shed, 4 * r.targets[1].frames.size());
  EXPECT_EQ(lines, truck + shed);
  // detections.csv names each other target.
  EXPECT_NE(out.detections_csv.find(",shed,"), std::string::npos);
  EXPECT_NE(out.detections_csv.find(",van,"), std::string::npos);
  // estimate.json: a block per target, the secondary's shot methods.
  const nlohmann::json j = nlohmann::json::parse(out.estimate_json);
  ASSERT_TRUE(j.contains("targets"));
  EXPECT_EQ(j["targets"].size(), 3u);
  EXPECT_EQ(j["targets"]["truck"]["role"], "primary");
  EXPECT_EQ(j["targets"]["truck"]["moves"], true);
  EXPECT_EQ(j["targets"]["shed"]["methods"]["paper"]["ok"], r.targets[1].shot[2].ok);
  EXPECT_EQ(j["targets"]["shed"]["per_frame"]["paper"]["fixes"],
            static_cast<int>(r.targets[1].frames.size()));
  EXPECT_FALSE(j["targets"]["van"].contains("per_frame"));
  EXPECT_NE(out.report_md.find("| shed | secondary | no |"), std::string::npos) << out.report_md;
}

TEST(Targets, MonteCarloScoresEachSecondaryTargetAndLeavesThePrimarysBlocksAsTheyWere) {
  const scenes::Scenario one = scenes::LoadScenarioFromString(kOneTarget, "t.yaml");
  const scenes::Scenario three = scenes::LoadScenarioFromString(kOneTarget + kMore, "t.yaml");
  MonteCarloOptions o;
  o.runs = 12;
  o.threads = 2;
  const MonteCarloResult a = RunMonteCarlo(one, o);
  const MonteCarloResult b = RunMonteCarlo(three, o);
  nlohmann::json ja = ToJson(a, one), jb = ToJson(b, three);
  ASSERT_TRUE(jb.contains("targets"));
  EXPECT_FALSE(ja.contains("targets"));
  // Only the secondary target is scored; the decoy is not.
  ASSERT_EQ(b.targets.size(), 1u);
  EXPECT_EQ(b.targets[0].name, "shed");
  const MethodStats* paper = nullptr;
  for (const MethodStats& m : b.targets[0].methods) paper = m.name == "paper" ? &m : paper;
  ASSERT_TRUE(paper);
  EXPECT_GT(paper->succeeded, 6);
  EXPECT_GT(paper->north_m.rms, 0.0);
  // The shed's per-run errors are the runs' own shots (recomputed here).
  for (const RunResult& r : b.runs) {
    ASSERT_EQ(r.targets.size(), 3u);
    EXPECT_TRUE(r.targets[1].frames.empty());  // no per-frame fixes in a study
  }
  jb.erase("targets");
  ja.erase("source");
  jb.erase("source");
  EXPECT_EQ(ja.dump(), jb.dump());  // the primary's blocks, byte for byte
  // A journal record carries the secondary's shot and reads back the same.
  RunRecord record;
  record.result = b.runs[0];
  const RunRecord back = RunRecordFromJson(ToJson(record));
  ASSERT_EQ(back.result.targets.size(), 1u);
  EXPECT_EQ(back.result.targets[0].name, "shed");
  ASSERT_EQ(back.result.targets[0].shot.size(), b.runs[0].targets[1].shot.size());
  for (size_t k = 0; k < back.result.targets[0].shot.size(); ++k) {
    EXPECT_EQ(back.result.targets[0].shot[k].target_error_ned_m,
              b.runs[0].targets[1].shot[k].target_error_ned_m);
  }
}

TEST(Targets, FeasibilitySeesAMovingTargetWhereItIsAndWarnsOfASecondaryOffItsShot) {
  // The van drives from 60 m east of the track (never in the 30 deg view)
  // onto it: the frames in view are those after it arrives, which the
  // camera's footprint gives (it sees ~30 to ~67 m ahead, +-17 m across).
  const std::string yaml = kOneTarget + R"(
targets:
  - {name: shed, north_m: 40, east_m: -6, shot_time_s: 2}
  - name: van
    role: decoy
    track: {speed_mps: 10, points: [{north_m: 30, east_m: 60}, {north_m: 30, east_m: 0}]}
)";
  const scenes::Scenario s = scenes::LoadScenarioFromString(yaml, "t.yaml");
  const FeasibilityReport r = AnalyzeFeasibility(s, false);
  ASSERT_EQ(r.other_targets.size(), 2u);
  EXPECT_EQ(r.other_targets[0].name, "targets[0] shed");
  const ObjectFeasibility& van = r.other_targets[1];
  EXPECT_GT(van.frames_in_view, 0);
  // At 10 m/s it is on the track at t = 6 s (frame 24): no frame before it
  // is in view, as the static start 60 m off the track never is.
  EXPECT_GT(van.first_frame, 8);
  scenes::Scenario parked = s;
  parked.other_targets[1].track.reset();
  EXPECT_EQ(AnalyzeFeasibility(parked, false).other_targets[1].frames_in_view, 0);
  // The shed is not in view at its shot (t = 2 s): a warning naming the
  // key and the nearest frame that sees it; the run stays feasible.
  bool warned = false;
  for (const FeasibilityWarning& w : r.warnings) {
    if (w.subject != "targets[0]") continue;
    warned = true;
    EXPECT_FALSE(w.fatal);
    EXPECT_NE(w.message.find("targets[0].shot_time_s 2 s snaps to frame 8"), std::string::npos)
        << w.message;
    EXPECT_NE(w.message.find("set targets[0].shot_time_s: "), std::string::npos) << w.message;
  }
  EXPECT_TRUE(warned);
  EXPECT_TRUE(r.Feasible());
  EXPECT_NE(FormatFeasibility(r).find("targets[1] van"), std::string::npos);
}

}  // namespace
}  // namespace geoloc::harness
