// The feasibility analysis's words (feasibility.h): why an object is never
// in view or never detected and what to change, the warnings of
// AnalyzeFeasibility and the text of FormatFeasibility.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "feasibility_internal.h"
#include "geoloc/geometry/frame_timing.h"
#include "geoloc/geometry/rotation.h"
#include "geoloc/harness/evaluation/feasibility.h"
#include "geoloc/scenes/camera_pose.h"
#include "geoloc/scenes/trajectory.h"

namespace geoloc::harness {
namespace feasibility_internal {
namespace {

// Why a point is in no frame: the camera looks away from it, or it passes
// outside the field of view; with what to change.
std::string WhyNeverInView(const Flight& f, const std::string& what, const Eigen::Vector3d& p) {
  const scenes::Scenario& s = f.scenario;
  // The presets' own advice; a fixed mount of any azimuth or a gimbal gets
  // the general one below.
  const bool side = s.camera.mount == scenes::CameraMountKind::kSide;
  const bool forward = s.camera.mount == scenes::CameraMountKind::kForward;
  bool ever_right = false;  // starboard of the track in some frame
  bool ever_ahead = false;
  int nearest = -1;
  double nearest_outside_px = std::numeric_limits<double>::infinity();
  Eigen::Vector2d nearest_px = Eigen::Vector2d::Zero();
  const auto& in = s.camera.intrinsics;
  for (int k = 0; k < static_cast<int>(f.poses.size()); ++k) {
    const scenes::TruthPose& pose = f.poses[k];
    const Eigen::Vector2d heading(std::cos(pose.yaw_rad), std::sin(pose.yaw_rad));
    const Eigen::Vector2d d = (p - pose.p_in_nav).head<2>();
    // NED: a positive z of heading x d turns north towards east, clockwise
    // seen from above: d is to the right (starboard).
    if (heading.x() * d.y() - heading.y() * d.x() > 0.0) ever_right = true;
    if (heading.dot(d) > 0.0) ever_ahead = true;
    const auto px = scenes::ProjectFromNav(f.camera, f.nav_from_camera[k], p);
    if (!px) continue;
    const double du = std::max({0.0, -0.5 - px->x(), px->x() - (in.width_px - 0.5)});
    const double dv = std::max({0.0, -0.5 - px->y(), px->y() - (in.height_px - 0.5)});
    const double outside = std::hypot(du, dv);
    if (outside < nearest_outside_px) {
      nearest_outside_px = outside;
      nearest = k;
      nearest_px = *px;
    }
  }
  const std::string never = "the " + what + " is in view in 0 frames: ";
  if (side && !ever_right) {
    if (s.flight.path == scenes::PathKind::kArc &&
        s.flight.arc.direction == scenes::ArcDirection::kCounterClockwise) {
      return never +
             "camera.mount is side, which looks to starboard (right of the track), but on a "
             "counterclockwise arc the circle's centre is on the left, so the camera looks away "
             "from the circle; set flight.arc.direction: clockwise";
    }
    return never + "camera.mount is side, which looks to starboard (right of the track), but the " +
           what + " is left of the track in every frame; fly the other way (the " + what +
           " on the right) or move the " + what;
  }
  if (forward && !ever_ahead) {
    return never + "camera.mount is forward, which looks ahead along the track, but the " + what +
           " is behind the UAV in every frame; start the flight before the " + what +
           " or reverse its direction";
  }
  const bool gimbal = s.camera.mount == scenes::CameraMountKind::kGimbal;
  const std::string aim =
      gimbal ? "camera.gimbal (its mode and angle limits)" : "camera.depression_deg";
  if (nearest < 0) {
    return never + "it is behind the camera in every frame; move the " + what +
           " in front of the camera's view or change " + aim;
  }
  const scenes::TruthPose& pose = f.poses[nearest];
  const Eigen::Vector3d d = p - pose.p_in_nav;
  const double below_deg = geometry::RadToDeg(std::atan2(d.z(), d.head<2>().norm()));
  const double half_v_deg = geometry::RadToDeg(std::atan(0.5 * in.height_px / in.fy_px));
  return never + "at its nearest to the image (frame " + std::to_string(nearest) +
         ", t = " + Num(pose.time_s) + " s) it would be at pixel (" + Fixed(nearest_px.x(), 0) +
         ", " + Fixed(nearest_px.y(), 0) + "), outside the " + std::to_string(in.width_px) + " x " +
         std::to_string(in.height_px) + " image, " + Fixed(d.norm(), 1) + " m away and " +
         Fixed(below_deg, 1) + " deg below the horizon; the camera looks " +
         (gimbal ? std::string("where camera.gimbal points it")
                 : Num(s.camera.depression_deg) + " deg down") +
         " and sees +-" + Fixed(half_v_deg, 1) + " deg about that; move the " + what +
         " nearer the track, or change " + aim + " or camera.fov_deg";
}

// The smallest tag edge that the detector would resolve at the tag's
// closest frame, rounded up to 0.1 m.
double SizeNeededM(const ObjectFeasibility& tag) {
  if (!(tag.closest_size_px > 0.0)) return 0.0;
  return std::ceil(10.0 * tag.size_m * tag.min_size_px / tag.closest_size_px) / 10.0;
}

// "detected in N: <why>" for a tag that is in view but too seldom usable.
std::string WhyUndetected(const ObjectFeasibility& tag) {
  if (tag.closest_size_px < tag.floor_size_px) {
    return TagSizeNote(tag) + "; set " + tag.name + ".size_m to at least " + Num(SizeNeededM(tag)) +
           " m, or fly closer (flight.altitude_m) or narrow camera.fov_deg";
  }
  return "its " + Num(tag.size_m) + " m tag is large enough (" + Fixed(tag.closest_size_px, 0) +
         " px at its closest) but never wholly inside the image; keep the whole tag in view";
}

// ", hidden by terrain in 30" ("" for an object the terrain never hides).
std::string HiddenCount(const ObjectFeasibility& o) {
  return o.frames_hidden > 0 ? ", hidden by terrain in " + std::to_string(o.frames_hidden) : "";
}

// Where the terrain first hid `o` and what to change, for the messages.
std::string HiddenWhere(const Flight& f, const ObjectFeasibility& o, const std::string& what) {
  const scenes::TerrainObstruction& b = o.first_obstruction;
  return "the ground rises between the camera and the " + what + " (first at frame " +
         std::to_string(o.first_hidden_frame) +
         ", t = " + Num(f.poses[o.first_hidden_frame].time_s) + " s: at north " +
         Fixed(b.ground_in_nav.x(), 1) + " m, east " + Fixed(b.ground_in_nav.y(), 1) +
         " m it stands " + Fixed(b.above_sight_m, 2) +
         " m above the line of sight); fly higher (flight.altitude_m) or where the hill is not "
         "between the camera and the " +
         what + ", or move the " + what;
}

}  // namespace

void WarnGoi(const Flight& f, const MeasuredFrames& m, bool rendered,
             const FeasibilityOptions& options, FeasibilityReport& r) {
  const Warner warn{r};
  const scenes::Scenario& s = f.scenario;
  const int goi_tag = m.goi_tag;
  // The GOI: the calibration needs its bearings (eqs (9)-(14)).
  if (r.goi.frames_in_view == 0 && r.goi.frames_hidden > 0) {
    warn(true, "goi",
         "the GOI is in view in 0 frames" + HiddenCount(r.goi) + ": " +
             HiddenWhere(f, r.goi, "GOI"));
  } else if (r.goi.frames_in_view == 0) {
    warn(true, "goi", WhyNeverInView(f, "GOI", s.goi.p_in_nav));
  } else if (rendered && goi_tag < 0) {
    warn(true, "goi",
         "no world.tags item has role: goi, so the rendered mode never detects the GOI; mark the "
         "GOI with a tag (role: goi, at goi's north_m, east_m, down_m)");
  } else if (r.goi_bearings < options.min_goi_frames) {
    std::string message = "the GOI is in view in " + std::to_string(r.goi.frames_in_view) +
                          " frames" + HiddenCount(r.goi) + ", detected in " +
                          std::to_string(r.goi_bearings);
    if (rendered && r.goi.frames_hidden > 0) {
      message += ": " + HiddenWhere(f, r.goi, "GOI");
    } else if (rendered) {
      message += ": " + WhyUndetected(r.tags[goi_tag]);
    } else {
      message += "; the calibration needs at least " + std::to_string(options.min_goi_frames) +
                 ": fly longer in view of the GOI";
    }
    warn(true, "goi", message);
  }
}

void WarnTarget(const Flight& f, const MeasuredFrames& m, const scenes::Terrain* point_terrain,
                bool rendered, FeasibilityReport& r) {
  const Warner warn{r};
  const scenes::Scenario& s = f.scenario;
  const std::vector<int>& target_frames = m.target;
  const int target_tag = m.target_tag;
  // The target: the single shot needs it at the shot frame.
  if (r.target.frames_in_view == 0 && r.target.frames_hidden > 0) {
    warn(true, "target",
         "the target is in view in 0 frames" + HiddenCount(r.target) + ": " +
             HiddenWhere(f, r.target, "target"));
  } else if (r.target.frames_in_view == 0) {
    warn(true, "target", WhyNeverInView(f, "target", s.target.p_in_nav));
  } else if (rendered && target_tag < 0) {
    warn(true, "target",
         "no world.tags item has role: target, so the rendered mode never detects the target; "
         "mark it with a tag (role: target, at target's north_m, east_m, down_m)");
  } else if (target_frames.empty()) {
    warn(true, "target",
         "the target is in view in " + std::to_string(r.target.frames_in_view) + " frames" +
             HiddenCount(r.target) + ", detected in 0: " +
             (r.target.frames_hidden > 0 ? HiddenWhere(f, r.target, "target")
                                         : WhyUndetected(r.tags[target_tag])));
  } else if (!r.target_at_shot) {
    int nearest = target_frames.front();
    for (const int k : target_frames) {
      if (std::abs(k - r.shot_frame) < std::abs(nearest - r.shot_frame)) nearest = k;
    }
    // Hidden at the shot frame: in view there but for the terrain.
    bool shot_hidden = false;
    if (point_terrain) {
      const auto px =
          scenes::ProjectFromNav(f.camera, f.nav_from_camera[r.shot_frame], s.target.p_in_nav);
      shot_hidden =
          px && f.camera.InImage(*px) &&
          scenes::TerrainObstructs(*point_terrain, f.nav_from_camera[r.shot_frame].translation,
                                   s.target.p_in_nav);
    }
    warn(true, "target",
         "target.shot_time_s " + Num(s.target.shot_time_s, 10) + " s snaps to the nearest frame, " +
             std::to_string(r.shot_frame) + " (t = " + Num(r.shot_frame_time_s, 10) +
             " s), where the target is " + (rendered ? "not detectable" : "not in view") +
             (shot_hidden ? " (hidden by terrain)" : "") + "; it is " +
             (rendered ? "detectable" : "in view") + " in " + std::to_string(target_frames.size()) +
             " frames, from t = " + Num(scenes::FrameTime(s, target_frames.front()), 10) + " to " +
             Num(scenes::FrameTime(s, target_frames.back()), 10) + " s; set target.shot_time_s: " +
             Num(scenes::FrameTime(s, nearest), 10) + " (the nearest)");
  }
}

void WarnSecondaryTargets(const Flight& f, const MeasuredFrames& m, bool rendered,
                          FeasibilityReport& r) {
  const Warner warn{r};
  const scenes::Scenario& s = f.scenario;
  const std::vector<std::vector<int>>& other_frames = m.other_targets;
  // The secondary targets: each needs its shot frame, but the primary's
  // run does not need them, so these are warnings (decoys need nothing).
  for (size_t j = 0; j < s.other_targets.size(); ++j) {
    const scenes::TargetSpec& t = s.other_targets[j];
    if (t.role != scenes::TargetRole::kSecondary) continue;
    const std::string key = s.TargetKey(j + 1);
    const std::vector<int>& frames = other_frames[j];
    const int shot = geometry::NearestSample(t.shot_time_s, s.camera.frame_rate_hz, r.frame_count);
    if (frames.empty()) {
      warn(false, key,
           key + " (\"" + t.name + "\") is " +
               (r.other_targets[j].frames_in_view == 0
                    ? std::string("in view in 0 frames")
                    : "in view in " + std::to_string(r.other_targets[j].frames_in_view) +
                          " frames but " + (rendered ? "detectable" : "measured") + " in 0") +
               ", so it is never located; move it into the camera's view (or its tag, " + key +
               ".tag_id, large enough)");
    } else if (std::find(frames.begin(), frames.end(), shot) == frames.end()) {
      int nearest = frames.front();
      for (const int k : frames) {
        if (std::abs(k - shot) < std::abs(nearest - shot)) nearest = k;
      }
      warn(false, key,
           key + ".shot_time_s " + Num(t.shot_time_s, 10) + " s snaps to frame " +
               std::to_string(shot) + ", where \"" + t.name + "\" is not " +
               (rendered ? "detectable" : "in view") + "; it is in " +
               std::to_string(frames.size()) + " frames; set " + key +
               ".shot_time_s: " + Num(scenes::FrameTime(s, nearest), 10) + " (the nearest)");
    }
  }
}

void WarnPartlyHidden(const Flight& f, FeasibilityReport& r) {
  const Warner warn{r};
  // The GOI and the target hidden in some frames but not fatally: those
  // frames give no measurement.
  for (const ObjectFeasibility* o : {&r.goi, &r.target}) {
    const std::string what = o == &r.goi ? "GOI" : "target";
    const bool fatal_already =
        std::any_of(r.warnings.begin(), r.warnings.end(),
                    [&](const FeasibilityWarning& w) { return w.fatal && w.subject == o->name; });
    if (o->frames_hidden > 0 && !fatal_already) {
      warn(false, o->name,
           "the " + what + " is in view in " + std::to_string(o->frames_in_view) + " frames" +
               HiddenCount(*o) + ", which give no measurement: " + HiddenWhere(f, *o, what));
    }
  }
}

void WarnGimbalLag(const scenes::Scenario& s, FeasibilityReport& r) {
  const Warner warn{r};
  // A rate-limited gimbal that falls behind its command by more than half
  // the field of view: what it aims at may leave the image there.
  if (r.gimbal_lag && r.gimbal_lag->frames_over > 0) {
    const GimbalLag& g = *r.gimbal_lag;
    warn(false, "camera.gimbal",
         "camera.gimbal.max_rate_deg_s " + Num(g.max_rate_deg_s, 10) +
             " deg/s: the camera lags its aim by more than half the field of view (" +
             Num(g.half_fov_deg) + " deg) in " + std::to_string(g.frames_over) +
             " frames, from t = " + Num(scenes::FrameTime(s, g.first_over), 10) + " to " +
             Num(scenes::FrameTime(s, g.last_over), 10) + " s (at most " + Num(g.max_lag_deg) +
             " deg, frame " + std::to_string(g.max_lag_frame) +
             "): what it aims at may leave the image; raise camera.gimbal.max_rate_deg_s or "
             "command a slower sweep");
  }
}

void WarnTagSizes(const scenes::Scenario& s, const MeasuredFrames& m, FeasibilityReport& r) {
  const Warner warn{r};
  const int goi_tag = m.goi_tag;
  const int target_tag = m.target_tag;
  // The GOI's and the target's tags under the guide size but over the
  // floor: the detector may or may not find them (the bundled loiter's
  // 1.5 m tags at 86 m are 21 px and are detected in every frame).
  for (const int index : {goi_tag, target_tag}) {
    if (index < 0) continue;
    const ObjectFeasibility& t = r.tags[index];
    if (t.frames_usable > 0 && !TagSizeNote(t).empty()) {
      warn(false, t.name,
           TagSizeNote(t) + "; detection may fail, set " + t.name + ".size_m to " +
               Num(SizeNeededM(t)) + " m to be sure");
    }
  }

  // Clutter tags: too small changes nothing in the estimate, but is likely
  // not what was meant.
  for (size_t i = 0; i < r.tags.size(); ++i) {
    const int index = static_cast<int>(i);
    if (index == goi_tag || index == target_tag) continue;
    if (s.world.tags[i].role == scenes::TagRole::kTarget) continue;  // another target's
    const ObjectFeasibility& t = r.tags[i];
    if (t.frames_in_view > 0 && !TagSizeNote(t).empty()) {
      warn(false, t.name,
           "clutter, in view in " + std::to_string(t.frames_in_view) +
               " frames: " + TagSizeNote(t) + "; detection may fail (no effect on the estimate)");
    }
  }
}

}  // namespace feasibility_internal

using feasibility_internal::Fixed;
using feasibility_internal::Num;

std::string TagSizeNote(const ObjectFeasibility& tag) {
  if (!tag.is_tag || tag.frames_in_view == 0 || !(tag.min_size_px > 0.0)) return "";
  if (tag.closest_size_px >= tag.min_size_px) return "";
  // One decimal when whole pixels would read as the threshold itself
  // ("24 px, below ~24 px").
  const bool near = std::lround(tag.closest_size_px) >= std::lround(tag.min_size_px);
  return Num(tag.size_m) + " m tag is " + Fixed(tag.closest_size_px, near ? 1 : 0) +
         " px, below ~" + Fixed(tag.min_size_px, 0) + " px for " + tag.family +
         " (at its closest, frame " + std::to_string(tag.closest_frame) + ")";
}

std::string FormatFeasibility(const FeasibilityReport& r) {
  std::ostringstream out;
  out << "frames: " << r.frame_count << " over " << Num(r.duration_s, 6)
      << " s; single shot at frame " << r.shot_frame << " (t = " << Num(r.shot_frame_time_s, 6)
      << " s: target.shot_time_s snaps to the nearest frame)\n";
  out << "mode: "
      << (r.rendered ? "rendered (the GOI and target are seen through their tags; a tag needs ~3 "
                       "px per cell)"
                     : "synthetic (the GOI and target are measured whenever in view)")
      << "\n\n";
  out << "object           in view  hidden  frames      closest             farthest            "
         "detect >=  usable\n";
  auto row = [&out](const ObjectFeasibility& o) {
    std::ostringstream line;
    line.setf(std::ios::left);
    auto cell = [&line](const std::string& text, size_t width) {
      line << text << std::string(text.size() < width ? width - text.size() : 1, ' ');
    };
    cell(o.name, 17);
    cell(std::to_string(o.frames_in_view), 9);
    cell(std::to_string(o.frames_hidden), 8);
    cell(o.first_frame < 0 ? "-"
                           : std::to_string(o.first_frame) + ".." + std::to_string(o.last_frame),
         12);
    auto at = [&o](int frame, double range_m, double size_px) {
      if (frame < 0) return std::string("-");
      std::string text = Fixed(range_m, 1) + " m";
      if (o.is_tag) text += ", " + (std::isfinite(size_px) ? Fixed(size_px, 1) : "?") + " px";
      return text;
    };
    cell(at(o.closest_frame, o.closest_range_m, o.closest_size_px), 20);
    cell(at(o.farthest_frame, o.farthest_range_m, o.farthest_size_px), 20);
    cell(o.is_tag ? Fixed(o.min_size_px, 0) + " px" : "-", 11);
    line << (o.is_tag ? std::to_string(o.frames_usable) + " (" + o.family + " " +
                            std::to_string(o.id) + ", " + Num(o.size_m) + " m)"
                      : std::to_string(o.frames_usable));
    out << line.str() << "\n";
  };
  row(r.goi);
  row(r.target);
  for (const ObjectFeasibility& t : r.other_targets) row(t);
  for (const ObjectFeasibility& t : r.tags) row(t);
  out << "\nGOI bearings: " << r.goi_bearings
      << "; stereo pairs over the baseline: " << r.stereo_pairs;
  if (r.goi_bearings >= 2) out << " (threshold " << Num(r.baseline_threshold_m, 6) << " m)";
  out << "\n";
  out << "target at the shot frame: " << (r.target_at_shot ? "yes" : "no") << "\n";
  if (r.gimbal_lag) {
    const GimbalLag& g = *r.gimbal_lag;
    out << "gimbal lag behind its aim (max_rate_deg_s " << Num(g.max_rate_deg_s, 10)
        << "): at most " << Num(g.max_lag_deg) << " deg (frame " << g.max_lag_frame
        << "); over half the field of view (" << Num(g.half_fov_deg) << " deg) in " << g.frames_over
        << " frames\n";
  }
  if (r.warnings.empty()) {
    out << "\nno warnings\n";
  } else {
    out << "\n";
    for (const FeasibilityWarning& w : r.warnings) {
      out << (w.fatal ? "error: " : "warning: ") << w.subject << ": " << w.message << "\n";
    }
  }
  out << "\n"
      << (r.Feasible() ? "feasible" : "NOT feasible: an error above says what to change") << "\n";
  return out.str();
}

}  // namespace geoloc::harness
