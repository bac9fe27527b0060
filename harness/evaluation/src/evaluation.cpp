#include "geoloc/harness/evaluation/evaluation.h"

#include <cmath>
#include <optional>
#include <sstream>
#include <string>

#include "evaluation_methods.h"
#include "geoloc/estimator/consistency.h"
#include "geoloc/estimator/joint_estimator.h"
#include "geoloc/estimator/target_fusion.h"
#include "geoloc/estimator/target_geolocation.h"
#include "geoloc/estimator/terrain_geolocation.h"
#include "geoloc/geometry/frame_timing.h"
#include "geoloc/geometry/rotation.h"
#include "geoloc/harness/evaluation/feasibility.h"
#include "geoloc/harness/evaluation/terrain_model.h"
#include "geoloc/harness/sources/estimator_config.h"
#include "geoloc/harness/sources/synthetic_source.h"
#include "geoloc/scenes/camera_model.h"
#include "geoloc/scenes/camera_pose.h"
#include "geoloc/scenes/input_file.h"
#include "geoloc/scenes/message_number.h"
#include "geoloc/scenes/trajectory.h"

namespace geoloc::harness {
int ShotFrame(const scenes::Scenario& scenario, double shot_time_s) {
  return geometry::NearestSample(shot_time_s, scenario.camera.frame_rate_hz,
                                 scenes::FrameCount(scenario));
}

Observations CollectObservations(const scenes::Scenario& scenario, ObservationSource& source,
                                 const std::function<void(const FrameObservation&)>& on_frame) {
  std::vector<int> other_shot_frames;
  for (const scenes::TargetSpec& t : scenario.other_targets) {
    other_shot_frames.push_back(ShotFrame(scenario, t.shot_time_s));
  }
  return CollectObservations(scenario.camera.intrinsics,
                             ShotFrame(scenario, scenario.target.shot_time_s), source, on_frame,
                             other_shot_frames);
}

Observations CollectObservations(const scenes::CameraIntrinsics& intrinsics, int shot_frame,
                                 ObservationSource& source,
                                 const std::function<void(const FrameObservation&)>& on_frame,
                                 const std::vector<int>& other_shot_frames) {
  Observations obs;
  const scenes::CameraModel camera(intrinsics);
  obs.frames.reserve(source.frame_count());
  // Every measured pixel is undistorted in one call after the flight (the
  // per-call set-up of OpenCV's undistortion cost more than the
  // undistortion; issue 13): the bearings are filled in at the end.
  std::vector<Eigen::Vector2d> goi_px, target_px;
  std::vector<std::vector<Eigen::Vector2d>> other_px;
  std::vector<int> other_shot_bearing;
  int shot_bearing = -1;  // index into target_bearings of the shot frame's
  for (int k = 0; k < source.frame_count(); ++k) {
    const FrameObservation f = source.Observe(k);
    auto bearing = [&](const PointSighting& s, std::vector<Eigen::Vector2d>& pixels) {
      estimator::Bearing b;
      b.nav = f.nav;
      if (f.gimbal_reported) b.R_body_from_camera = scenes::BodyFromGimbal(*f.gimbal_reported);
      pixels.push_back(s.measured_px);
      return b;
    };
    if (f.goi.detected) obs.goi_bearings.push_back(bearing(f.goi, goi_px));
    if (f.target.detected) {
      obs.target_bearings.push_back(bearing(f.target, target_px));
      obs.target_bearing_frames.push_back(k);
    }
    if (k == shot_frame) {
      obs.target_shot_time_s = f.time_s;
      obs.target_in_view = f.target.detected;
      if (f.target.detected) shot_bearing = static_cast<int>(obs.target_bearings.size()) - 1;
    }
    if (obs.other_targets.size() < f.other_targets.size()) {
      obs.other_targets.resize(f.other_targets.size());
      other_px.resize(f.other_targets.size());
      other_shot_bearing.resize(f.other_targets.size(), -1);
      for (std::size_t j = 0; j < obs.other_targets.size(); ++j) {
        obs.other_targets[j].shot_frame = j < other_shot_frames.size() ? other_shot_frames[j] : 0;
      }
    }
    for (std::size_t j = 0; j < f.other_targets.size(); ++j) {
      OtherTargetBearings& o = obs.other_targets[j];
      const PointSighting& sighting = f.other_targets[j];
      o.frames_in_view += sighting.in_view ? 1 : 0;
      if (sighting.detected) {
        o.bearings.push_back(bearing(sighting, other_px[j]));
        o.frames.push_back(k);
      }
      if (k == o.shot_frame) {
        o.shot_time_s = f.time_s;
        o.in_view_at_shot = sighting.detected;
        if (sighting.detected) other_shot_bearing[j] = static_cast<int>(o.bearings.size()) - 1;
      }
    }
    if (on_frame) on_frame(f);
    obs.frames.push_back(f);
  }
  const std::vector<Eigen::Vector2d> goi_xy = camera.NormalizedFromPixels(goi_px);
  for (std::size_t i = 0; i < goi_xy.size(); ++i) obs.goi_bearings[i].xy_image = goi_xy[i];
  const std::vector<Eigen::Vector2d> target_xy = camera.NormalizedFromPixels(target_px);
  for (std::size_t i = 0; i < target_xy.size(); ++i) obs.target_bearings[i].xy_image = target_xy[i];
  if (shot_bearing >= 0) obs.target_bearing = obs.target_bearings[shot_bearing];
  for (std::size_t j = 0; j < obs.other_targets.size(); ++j) {
    OtherTargetBearings& o = obs.other_targets[j];
    if (other_px[j].empty()) continue;
    const std::vector<Eigen::Vector2d> xy = camera.NormalizedFromPixels(other_px[j]);
    for (std::size_t i = 0; i < xy.size(); ++i) o.bearings[i].xy_image = xy[i];
    if (other_shot_bearing[j] >= 0) o.shot_bearing = o.bearings[other_shot_bearing[j]];
  }
  obs.frames_flown = source.frame_count();
  return obs;
}

const MethodResult* RunResult::Find(const std::string& name) const {
  for (const MethodResult& m : methods) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

std::optional<double> LevelFlightTrueRelativeAltitudeM(const scenes::Scenario& scenario) {
  const scenes::Trajectory trajectory(scenario.flight);
  if (trajectory.path().Climbs()) return std::nullopt;
  // The GOI below the (constant) flight altitude, paper sign.
  return trajectory.At(0.0).p_in_nav.z() - scenario.goi.p_in_nav.z();
}

double TrueRelativeAltitudeM(const scenes::Scenario& scenario, double reference_down_m) {
  return LevelFlightTrueRelativeAltitudeM(scenario).value_or(reference_down_m -
                                                             scenario.goi.p_in_nav.z());
}

using evaluation_internal::FailureWords;
using evaluation_internal::JointCalibrate;
using evaluation_internal::MethodsForTarget;
using evaluation_internal::Num;
using evaluation_internal::OtherView;
using evaluation_internal::PaperCalibration;
using evaluation_internal::PrimaryView;

std::string JointMethodOptions::Check() const {
  if (std::string bad = joint.Check(); !bad.empty()) return bad;
  return fusion.Check();
}

namespace {

// The fixed mount every estimator takes; for a gimbal, whose bearings each
// carry the mount of their reported angles, a placeholder no bearing uses
// (checked: a bearing without its mount would otherwise take it).
Eigen::Matrix3d FixedMountOrChecked(const scenes::Scenario& scenario, const Observations& obs) {
  if (scenario.camera.mount != scenes::CameraMountKind::kGimbal) {
    return scenes::BodyFromCamera(scenario.camera);
  }
  std::vector<const std::vector<estimator::Bearing>*> lists = {&obs.goi_bearings,
                                                               &obs.target_bearings};
  for (const OtherTargetBearings& o : obs.other_targets) lists.push_back(&o.bearings);
  for (const auto* list : lists) {
    for (const estimator::Bearing& b : *list) {
      if (!b.R_body_from_camera) {
        throw scenes::InputError(
            "camera.mount is gimbal but a bearing at t = " + Num(b.nav.time_s) +
            " s has no reported gimbal angles; the source must report them every frame");
      }
    }
  }
  return Eigen::Matrix3d::Identity();
}

}  // namespace

RunResult RunSynthetic(const scenes::Scenario& scenario, std::uint64_t seed,
                       std::uint64_t run_index, const JointMethodOptions& joint_options) {
  // Checked before the flight is simulated, not after.
  if (const std::string bad = joint_options.Check(); !bad.empty()) throw scenes::InputError(bad);
  SyntheticObservationSource source(scenario, seed, run_index);
  return EstimateAndScore(scenario, CollectObservations(scenario, source), run_index,
                          joint_options);
}

RunResult EstimateAndScore(const scenes::Scenario& scenario, const Observations& obs,
                           std::uint64_t run_index, const JointMethodOptions& joint_options) {
  // A bad setting would fail every run's joint methods alike: say so once.
  if (const std::string bad = joint_options.Check(); !bad.empty()) throw scenes::InputError(bad);
  RunResult r;
  r.run_index = run_index;
  r.truth_known = obs.truth_known;
  r.goi_bearings = static_cast<int>(obs.goi_bearings.size());
  r.target_bearings = static_cast<int>(obs.target_bearings.size());
  const Eigen::Matrix3d R_body_from_camera = FixedMountOrChecked(scenario, obs);

  // The paper's calibration also starts the joint estimator, so it runs
  // whenever either is asked for; only the selected methods are reported,
  // in the fixed order of EstimatorSpec::AllMethods().
  FailureWords words(scenario, obs);
  const bool joint = scenario.estimator.Runs("joint") || scenario.estimator.Runs("joint_fused");
  if (scenario.estimator.Runs("paper") || joint) {
    r.paper_calibration =
        PaperCalibration(scenario, obs, R_body_from_camera, &r.calibration, words);
    if (joint) {
      r.joint = JointCalibrate(scenario, obs, R_body_from_camera, r.calibration,
                               r.paper_calibration, joint_options);
    }
  }
  r.methods = MethodsForTarget(scenario, PrimaryView(scenario, obs, words), R_body_from_camera,
                               r.calibration, r.paper_calibration, r.joint, joint_options,
                               obs.truth_known.camera_pose);
  return r;
}

namespace {

// Every frame's fix of one target by the single-frame methods.
std::vector<TargetFrameResult> FrameFixes(const scenes::Scenario& scenario,
                                          const scenes::TargetSpec& target,
                                          const std::vector<estimator::Bearing>& bearings,
                                          const std::vector<int>& frames,
                                          const Eigen::Matrix3d& R_body_from_camera,
                                          const RunResult& r) {
  std::vector<TargetFrameResult> out;
  const bool paper_ok = r.paper_calibration.ok && r.calibration.status == estimator::Status::kOk;
  // The scenario's terrain once, not per frame (each frame's flat fallback
  // is the target's own down there).
  const std::shared_ptr<const scenes::Terrain> terrain =
      scenario.estimator.Runs("terrain") ? ScenarioTerrain(scenario) : nullptr;
  for (std::size_t i = 0; i < bearings.size(); ++i) {
    const estimator::Bearing& b = bearings[i];
    TargetFrameResult f;
    f.frame = frames[i];
    f.time_s = b.nav.time_s;
    f.truth_in_nav = target.PositionAt(b.nav.time_s);
    auto add = [&](const std::string& method, const estimator::TargetFix& fix) {
      TargetFrameFix x;
      x.method = method;
      x.ok = fix.status == estimator::Status::kOk;
      if (x.ok) {
        x.p_in_nav = fix.p_in_nav;
        x.error_ned_m = fix.p_in_nav - f.truth_in_nav;
      } else {
        x.reason = estimator::StatusName(fix.status);
      }
      f.fixes.push_back(x);
    };
    auto failed = [&](const std::string& method, const std::string& reason) {
      TargetFrameFix x;
      x.method = method;
      x.reason = reason;
      f.fixes.push_back(x);
    };
    if (scenario.estimator.Runs("usual")) {
      add("usual", estimator::LocateTargetUsualApproach(b, R_body_from_camera, f.truth_in_nav.z()));
    }
    if (scenario.estimator.Runs("terrain")) {
      estimator::TerrainRayCastOptions o;
      o.terrain_height_error_m = scenario.estimator.terrain_height_error_m;
      add("terrain", estimator::LocateTargetOnTerrain(
                         b, R_body_from_camera, TerrainModelFor(terrain, f.truth_in_nav.z()), o));
    }
    if (scenario.estimator.Runs("paper")) {
      if (paper_ok) {
        add("paper",
            estimator::LocateTargetSingleShot(b, R_body_from_camera, r.calibration.calibration));
      } else {
        failed("paper", r.paper_calibration.reason);
      }
    }
    if (scenario.estimator.Runs("joint")) {
      if (r.joint.ok) {
        add("joint", estimator::LocateTargetSingleShot(b, R_body_from_camera, r.joint.calibration));
      } else {
        failed("joint", r.joint.reason);
      }
    }
    out.push_back(std::move(f));
  }
  return out;
}

}  // namespace

void ScoreTargets(const scenes::Scenario& scenario, const Observations& obs, RunResult& r,
                  const JointMethodOptions& joint_options, bool per_frame) {
  const Eigen::Matrix3d R_body_from_camera = FixedMountOrChecked(scenario, obs);
  r.targets.clear();
  {
    TargetResult t;
    t.name = scenario.target.name;
    t.role = scenario.target.role;
    t.moves = scenario.target.moves();
    if (obs.truth_known.camera_pose) {
      t.frames_in_view = 0;
      for (const FrameObservation& f : obs.frames) t.frames_in_view += f.target.in_view ? 1 : 0;
    }
    t.frames_detected = static_cast<int>(obs.target_bearings.size());
    t.shot_time_s = obs.target_shot_time_s;
    t.truth_at_shot_in_nav = scenario.target.PositionAt(t.shot_time_s);
    if (per_frame) {
      t.frames = FrameFixes(scenario, scenario.target, obs.target_bearings,
                            obs.target_bearing_frames, R_body_from_camera, r);
    }
    r.targets.push_back(std::move(t));
  }
  for (std::size_t j = 0; j < scenario.other_targets.size() && j < obs.other_targets.size(); ++j) {
    const scenes::TargetSpec& spec = scenario.other_targets[j];
    const OtherTargetBearings& o = obs.other_targets[j];
    TargetResult t;
    t.name = spec.name;
    t.role = spec.role;
    t.moves = spec.moves();
    t.frames_in_view = obs.truth_known.camera_pose ? o.frames_in_view : -1;
    t.frames_detected = static_cast<int>(o.bearings.size());
    if (spec.role != scenes::TargetRole::kDecoy) {
      t.shot_time_s = o.shot_time_s;
      t.truth_at_shot_in_nav = spec.PositionAt(t.shot_time_s);
      t.shot = MethodsForTarget(scenario, OtherView(scenario, obs, j), R_body_from_camera,
                                r.calibration, r.paper_calibration, r.joint, joint_options,
                                obs.truth_known.camera_pose);
      if (per_frame)
        t.frames = FrameFixes(scenario, spec, o.bearings, o.frames, R_body_from_camera, r);
    }
    r.targets.push_back(std::move(t));
  }
}

}  // namespace geoloc::harness
