#include "geoloc/harness/evaluation/feasibility.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <optional>
#include <sstream>

#include "feasibility_internal.h"
#include "geoloc/estimator/relative_altitude.h"
#include "geoloc/geometry/frame_timing.h"
#include "geoloc/geometry/rotation.h"
#include "geoloc/harness/evaluation/terrain_model.h"
#include "geoloc/harness/sources/estimator_config.h"
#include "geoloc/scenes/camera_model.h"
#include "geoloc/scenes/camera_pose.h"
#include "geoloc/scenes/input_file.h"
#include "geoloc/scenes/message_number.h"
#include "geoloc/scenes/tag_geometry.h"
#include "geoloc/scenes/trajectory.h"

namespace geoloc::harness {
namespace {

using feasibility_internal::Flight;
using feasibility_internal::MeasuredFrames;
using feasibility_internal::Num;
using feasibility_internal::Warner;

Flight FlyTruth(const scenes::Scenario& s) {
  const bool gimbal = s.camera.mount == scenes::CameraMountKind::kGimbal;
  Flight f{s,
           scenes::CameraModel(s.camera.intrinsics),
           gimbal ? Eigen::Matrix3d::Identity() : scenes::BodyFromCamera(s.camera),
           {},
           {},
           {},
           {}};
  const scenes::Trajectory trajectory(s.flight);
  const scenes::GimbalTrack gimbal_track(s);
  const int n = scenes::FrameCount(s);
  for (int k = 0; k < n; ++k) {
    f.poses.push_back(trajectory.At(scenes::FrameTime(s, k)));
    Eigen::Matrix3d R_body_from_camera = f.R_body_from_camera;
    if (gimbal) {
      f.gimbal_angles.push_back(gimbal_track.At(f.poses.back()));
      R_body_from_camera = scenes::BodyFromGimbal(f.gimbal_angles.back());
      f.gimbal_body_from_camera.push_back(R_body_from_camera);
    }
    f.nav_from_camera.push_back(scenes::NavFromCamera(f.poses.back(), R_body_from_camera));
  }
  return f;
}

// Sees one object over every frame; `tag` is null for a point; `terrain`
// (null: none) hides what it stands in front of. `follows`: the moving
// target the object rides with (a moving target or its tag), translated by
// where that target is at each frame; null for a static one.
ObjectFeasibility Observe(const Flight& f, const std::string& name, const Eigen::Vector3d& p_in_nav,
                          const scenes::TagSpec* tag, const FeasibilityOptions& options,
                          const scenes::Terrain* terrain, std::vector<int>* usable_frames,
                          const scenes::TargetSpec* follows = nullptr) {
  ObjectFeasibility o;
  o.name = name;
  o.p_in_nav = p_in_nav;
  std::array<Eigen::Vector3d, 4> corners{};
  const double f_px = 0.5 * (f.camera.intrinsics().fx_px + f.camera.intrinsics().fy_px);
  if (tag) {
    o.is_tag = true;
    o.family = tag->family;
    o.id = tag->id;
    o.size_m = tag->size_m;
    o.min_size_px = options.min_px_per_cell * TagBorderCells(tag->family);
    o.floor_size_px = options.floor_px_per_cell * TagBorderCells(tag->family);
    corners = scenes::TagCorners(*tag, tag->p_in_nav);
  }
  const std::array<Eigen::Vector3d, 4> start_corners = corners;
  for (int k = 0; k < static_cast<int>(f.poses.size()); ++k) {
    Eigen::Vector3d p_at_k = p_in_nav;
    if (follows && follows->moves()) {
      const Eigen::Vector3d shift = follows->PositionAt(f.poses[k].time_s) - follows->p_in_nav;
      p_at_k += shift;
      for (int c = 0; c < 4; ++c) corners[c] = start_corners[c] + shift;
    }
    const std::optional<Eigen::Vector2d> centre =
        scenes::ProjectFromNav(f.camera, f.nav_from_camera[k], p_at_k);
    if (!centre || !f.camera.InImage(*centre)) continue;
    const Eigen::Vector3d& eye = f.nav_from_camera[k].translation;
    if (terrain) {
      if (const auto block = scenes::TerrainObstructs(*terrain, eye, p_at_k)) {
        if (o.frames_hidden++ == 0) {
          o.first_hidden_frame = k;
          o.first_obstruction = *block;
        }
        continue;
      }
    }
    ++o.frames_in_view;
    if (o.first_frame < 0) o.first_frame = k;
    o.last_frame = k;
    const double range_m = (p_at_k - f.poses[k].p_in_nav).norm();
    // The size across, f * size / range: the tag's edge as it would be
    // seen face-on at that range (the foreshortened axis is shorter; the
    // detector tolerates that, docs/scenario-format.md "scenario check").
    const double size_px = tag ? f_px * tag->size_m / range_m : 0.0;
    bool whole = true;  // every corner projects into the image
    for (int c = 0; tag && c < 4 && whole; ++c) {
      const auto p = scenes::ProjectFromNav(f.camera, f.nav_from_camera[k], corners[c]);
      whole = p && f.camera.InImage(*p) &&
              !(terrain && scenes::TerrainObstructs(*terrain, eye, corners[c]));  // behind a ridge
    }
    if (o.closest_frame < 0 || range_m < o.closest_range_m) {
      o.closest_frame = k;
      o.closest_range_m = range_m;
      o.closest_size_px = size_px;
    }
    if (o.farthest_frame < 0 || range_m > o.farthest_range_m) {
      o.farthest_frame = k;
      o.farthest_range_m = range_m;
      o.farthest_size_px = size_px;
    }
    const bool usable = !tag || (whole && o.floor_size_px > 0.0 && size_px >= o.floor_size_px);
    if (usable) {
      ++o.frames_usable;
      if (usable_frames) usable_frames->push_back(k);
    }
  }
  return o;
}

const scenes::TagSpec* TagWithRole(const scenes::Scenario& s, scenes::TagRole role, int* index) {
  for (size_t i = 0; i < s.world.tags.size(); ++i) {
    if (s.world.tags[i].role == role) {
      *index = static_cast<int>(i);
      return &s.world.tags[i];
    }
  }
  return nullptr;
}

std::string TagName(int index) { return "world.tags[" + std::to_string(index) + "]"; }

// Counts every object over the flight into `r` (the GOI, the target, the
// other targets, the world's tags) and the frames that would measure each
// into `m`; warns of a tag family the AprilTag library does not ship.
// `terrain` (null: none) hides the tags, and in the rendered mode the points.
void ObserveObjects(const Flight& f, bool rendered, const FeasibilityOptions& options,
                    const scenes::Terrain* terrain, MeasuredFrames& m, FeasibilityReport& r) {
  const scenes::Scenario& s = f.scenario;
  const Warner warn{r};
  std::vector<int>& goi_frames = m.goi;
  std::vector<int>& target_frames = m.target;
  // The synthetic source measures a point whenever it projects (no
  // occlusion), so the terrain hides the GOI and target in the rendered mode only.
  const scenes::Terrain* point_terrain = rendered ? terrain : nullptr;
  r.goi = Observe(f, "goi", s.goi.p_in_nav, nullptr, options, point_terrain,
                  rendered ? nullptr : &goi_frames);
  r.target = Observe(f, "target", s.target.p_in_nav, nullptr, options, point_terrain,
                     rendered ? nullptr : &target_frames, &s.target);
  // The other targets, each with the frames that would measure it.
  std::vector<std::vector<int>>& other_frames = m.other_targets;
  other_frames.resize(s.other_targets.size());
  for (size_t j = 0; j < s.other_targets.size(); ++j) {
    const scenes::TargetSpec& t = s.other_targets[j];
    r.other_targets.push_back(Observe(f, s.TargetKey(j + 1) + " " + t.name, t.p_in_nav, nullptr,
                                      options, point_terrain, rendered ? nullptr : &other_frames[j],
                                      &t));
  }
  int& goi_tag = m.goi_tag;
  int& target_tag = m.target_tag;
  if (s.has_world) {
    TagWithRole(s, scenes::TagRole::kGoi, &goi_tag);
    target_tag = s.TagOfTarget(0);
    const std::vector<const scenes::TargetSpec*> all = s.AllTargets();
    for (size_t i = 0; i < s.world.tags.size(); ++i) {
      const int index = static_cast<int>(i);
      std::vector<int>* frames = !rendered             ? nullptr
                                 : index == goi_tag    ? &goi_frames
                                 : index == target_tag ? &target_frames
                                                       : nullptr;
      const scenes::TargetSpec* follows = nullptr;  // the target this tag marks
      for (size_t t = 0; t < all.size(); ++t) {
        if (s.TagOfTarget(t) != index) continue;
        follows = all[t];
        if (t > 0 && rendered) frames = &other_frames[t - 1];
      }
      r.tags.push_back(Observe(f, TagName(index), s.world.tags[i].p_in_nav, &s.world.tags[i],
                               options, terrain, frames, follows));
      if (rendered && TagBorderCells(s.world.tags[i].family) == 0) {
        warn(true, TagName(index),
             TagName(index) + ".family '" + s.world.tags[i].family +
                 "' is not a family the AprilTag library ships; use one of tag16h5, tag25h9, "
                 "tag36h10, tag36h11, tagCircle21h7, tagCircle49h12, tagCustom48h12, "
                 "tagStandard41h12, tagStandard52h13");
      }
    }
  }
}

// The paper's stereo pairs over the noise-free bearings of the GOI's frames
// `m.goi` (r.stereo_pairs, r.baseline_threshold_m); a fatal warning when
// there is none.
void CountStereoPairs(const Flight& f, const MeasuredFrames& m, FeasibilityReport& r) {
  const scenes::Scenario& s = f.scenario;
  const Warner warn{r};
  const std::vector<int>& goi_frames = m.goi;
  // The paper's stereo pairs over the noise-free bearings of the GOI: the
  // estimator's own pair selection, eq (10) or (12).
  if (r.goi_bearings >= 2) {
    std::vector<estimator::Bearing> bearings;
    for (const int k : goi_frames) {
      const Eigen::Vector3d p_in_camera = f.nav_from_camera[k].InverseApply(s.goi.p_in_nav);
      estimator::Bearing b;
      b.nav.time_s = f.poses[k].time_s;
      b.nav.p_in_nav = f.poses[k].p_in_nav;
      b.nav.attitude = scenes::AttitudeOf(f.poses[k]);
      b.xy_image = p_in_camera.head<2>() / p_in_camera.z();
      if (!f.gimbal_body_from_camera.empty()) b.R_body_from_camera = f.gimbal_body_from_camera[k];
      bearings.push_back(b);
    }
    const estimator::RelativeAltitudeResult altitude =
        s.maneuver == scenes::Maneuver::kOverflight
            ? estimator::EstimateOverflightAltitude(bearings, f.R_body_from_camera,
                                                    OverflightOptionsFor(s).altitude)
            : estimator::EstimateLoiterAltitude(bearings, f.R_body_from_camera, 0.0,
                                                LoiterOptionsFor(s).altitude);
    r.stereo_pairs = altitude.pairs_used;
    r.baseline_threshold_m = altitude.baseline_threshold_m;
    if (altitude.pairs_used == 0) {
      r.stereo_message = altitude.message;
      warn(true, "flight", "no stereo pair of the GOI's bearings: " + altitude.message);
    }
  }
}

}  // namespace

std::string FeasibilityOptions::Check() const {
  if (!(std::isfinite(min_px_per_cell) && min_px_per_cell > 0.0)) {
    return "FeasibilityOptions.min_px_per_cell must be > 0 (got " + Num(min_px_per_cell) + ")";
  }
  if (!(std::isfinite(floor_px_per_cell) && floor_px_per_cell > 0.0 &&
        floor_px_per_cell <= min_px_per_cell)) {
    return "FeasibilityOptions.floor_px_per_cell must be in (0, min_px_per_cell] (got " +
           Num(floor_px_per_cell) + ")";
  }
  if (min_goi_frames < 2) {
    return "FeasibilityOptions.min_goi_frames must be >= 2 (got " + std::to_string(min_goi_frames) +
           ")";
  }
  return "";
}

int TagBorderCells(const std::string& family) {
  // width_at_border of AprilTag 3's families (the generated tag*.c files).
  static const std::pair<const char*, int> kCells[] = {
      {"tag16h5", 6},        {"tag25h9", 7},          {"tag36h10", 8},
      {"tag36h11", 8},       {"tagCircle21h7", 5},    {"tagCircle49h12", 5},
      {"tagCustom48h12", 6}, {"tagStandard41h12", 5}, {"tagStandard52h13", 6},
  };
  for (const auto& [name, cells] : kCells) {
    if (family == name) return cells;
  }
  return 0;
}

bool FeasibilityReport::Feasible() const {
  return std::none_of(warnings.begin(), warnings.end(),
                      [](const FeasibilityWarning& w) { return w.fatal; });
}

// How far a rate-limited gimbal's true optical axis trails the commanded
// one, frame by frame (nothing without a rate limit: the true angles are
// the command).
std::optional<GimbalLag> AnalyzeGimbalLag(const Flight& f) {
  const scenes::Scenario& s = f.scenario;
  if (s.camera.mount != scenes::CameraMountKind::kGimbal ||
      !(s.camera.gimbal.max_rate_deg_s > 0.0)) {
    return std::nullopt;
  }
  GimbalLag lag;
  lag.max_rate_deg_s = s.camera.gimbal.max_rate_deg_s;
  const scenes::CameraIntrinsics& k = s.camera.intrinsics;
  lag.half_fov_deg = geometry::RadToDeg(
      std::min(std::atan(0.5 * k.width_px / k.fx_px), std::atan(0.5 * k.height_px / k.fy_px)));
  for (int i = 0; i < static_cast<int>(f.poses.size()); ++i) {
    const Eigen::Vector3d axis = f.gimbal_body_from_camera[i].col(2);
    const Eigen::Vector3d aim =
        scenes::BodyFromGimbal(scenes::CommandedGimbalAngles(s, f.poses[i])).col(2);
    // atan2 of |a x b| and a . b: accurate at small angles, unlike acos.
    const double deg = geometry::RadToDeg(std::atan2(axis.cross(aim).norm(), axis.dot(aim)));
    if (deg > lag.max_lag_deg) {
      lag.max_lag_deg = deg;
      lag.max_lag_frame = i;
    }
    if (deg > lag.half_fov_deg) {
      ++lag.frames_over;
      if (lag.first_over < 0) lag.first_over = i;
      lag.last_over = i;
    }
  }
  return lag;
}

FeasibilityReport AnalyzeFeasibility(const scenes::Scenario& s, bool rendered,
                                     const FeasibilityOptions& options) {
  if (const std::string bad = options.Check(); !bad.empty()) throw scenes::InputError(bad);
  const std::shared_ptr<const scenes::Terrain> terrain = ScenarioTerrain(s);
  return AnalyzeFeasibility(s, rendered, options, terrain.get());
}

FeasibilityReport AnalyzeFeasibility(const scenes::Scenario& s, bool rendered,
                                     const FeasibilityOptions& options,
                                     const scenes::Terrain* terrain) {
  if (const std::string bad = options.Check(); !bad.empty()) throw scenes::InputError(bad);
  const Flight f = FlyTruth(s);
  FeasibilityReport r;
  r.rendered = rendered;
  r.frame_count = static_cast<int>(f.poses.size());
  r.duration_s = scenes::Trajectory(s.flight).duration_s();
  r.shot_frame =
      geometry::NearestSample(s.target.shot_time_s, s.camera.frame_rate_hz, r.frame_count);
  r.shot_frame_time_s = scenes::FrameTime(s, r.shot_frame);

  MeasuredFrames m;
  ObserveObjects(f, rendered, options, terrain, m, r);
  r.goi_bearings = static_cast<int>(m.goi.size());
  r.target_at_shot = std::find(m.target.begin(), m.target.end(), r.shot_frame) != m.target.end();
  namespace fi = feasibility_internal;
  fi::WarnGoi(f, m, rendered, options, r);
  CountStereoPairs(f, m, r);
  // The synthetic source measures a point whenever it projects (no
  // occlusion), so the terrain hides the GOI and target in the rendered mode only.
  fi::WarnTarget(f, m, rendered ? terrain : nullptr, rendered, r);
  fi::WarnSecondaryTargets(f, m, rendered, r);
  fi::WarnPartlyHidden(f, r);
  r.gimbal_lag = AnalyzeGimbalLag(f);
  fi::WarnGimbalLag(s, r);
  if (rendered) fi::WarnTagSizes(s, m, r);
  return r;
}

}  // namespace geoloc::harness
