#include "geoloc/scenes/camera_pose.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "geoloc/geometry/frame_timing.h"

namespace geoloc::scenes {

int FrameCount(const Scenario& scenario) {
  return geometry::SampleCount(Trajectory(scenario.flight).duration_s(),
                               scenario.camera.frame_rate_hz);
}

double FrameTime(const Scenario& scenario, int frame) {
  return geometry::SampleTime(frame, scenario.camera.frame_rate_hz);
}

Eigen::Matrix3d BodyFromCamera(const CameraSpec& camera) {
  if (camera.mount == CameraMountKind::kFixed) {
    return BodyFromFixedMount(camera.azimuth_deg, camera.depression_deg, camera.roll_deg);
  }
  if (camera.mount == CameraMountKind::kGimbal) {
    // A caller that reaches here took a gimbal for a fixed mount; its mount
    // is per frame (TrueBodyFromCamera, or the bearings' reported one).
    throw std::logic_error("BodyFromCamera: a gimbal has no fixed mount; use TrueBodyFromCamera");
  }
  const auto mount = camera.mount == CameraMountKind::kForward ? geometry::CameraMount::kForward
                                                               : geometry::CameraMount::kSide;
  return geometry::RotationBodyFromCamera(mount, geometry::DegToRad(camera.depression_deg));
}

geometry::Attitude AttitudeOf(const TruthPose& pose) {
  geometry::Attitude a;
  a.yaw_rad = pose.yaw_rad;
  a.pitch_rad = pose.pitch_rad;
  a.roll_rad = pose.roll_rad;
  return a;
}

geometry::Rigid3d NavFromCamera(const TruthPose& pose, const Eigen::Matrix3d& R_body_from_camera) {
  geometry::Rigid3d nav_from_camera;
  nav_from_camera.rotation = geometry::RotationNavFromBody(AttitudeOf(pose)) * R_body_from_camera;
  nav_from_camera.translation = pose.p_in_nav;
  return nav_from_camera;
}

namespace {

// Pan and tilt that put the optical axis along `d_in_body`.
GimbalAngles AnglesAlong(const Eigen::Vector3d& d_in_body) {
  GimbalAngles a;
  a.pan_rad = std::atan2(d_in_body.y(), d_in_body.x());
  a.tilt_rad = std::atan2(d_in_body.z(), d_in_body.head<2>().norm());
  return a;
}

GimbalAngles Clamped(const GimbalSpec& g, GimbalAngles a) {
  a.pan_rad =
      std::clamp(a.pan_rad, geometry::DegToRad(g.pan_min_deg), geometry::DegToRad(g.pan_max_deg));
  a.tilt_rad = std::clamp(a.tilt_rad, geometry::DegToRad(g.tilt_min_deg),
                          geometry::DegToRad(g.tilt_max_deg));
  return a;
}

GimbalAngles Scheduled(const std::vector<GimbalScheduleEntry>& table, double time_s) {
  auto angles = [](double pan_deg, double tilt_deg) {
    return GimbalAngles{geometry::DegToRad(pan_deg), geometry::DegToRad(tilt_deg)};
  };
  if (time_s <= table.front().time_s) return angles(table.front().pan_deg, table.front().tilt_deg);
  if (time_s >= table.back().time_s) return angles(table.back().pan_deg, table.back().tilt_deg);
  const auto next =
      std::upper_bound(table.begin(), table.end(), time_s,
                       [](double t, const GimbalScheduleEntry& e) { return t < e.time_s; });
  const GimbalScheduleEntry& b = *next;
  const GimbalScheduleEntry& a = *(next - 1);
  const double w = (time_s - a.time_s) / (b.time_s - a.time_s);
  return angles(a.pan_deg + w * (b.pan_deg - a.pan_deg),
                a.tilt_deg + w * (b.tilt_deg - a.tilt_deg));
}

// The mode's command at `pose`, clamped to the limits.
// `target`: aim target follows a moving target where it is at the pose's time.
GimbalAngles GimbalCommand(const GimbalSpec& g, const Eigen::Vector3d& goi_in_nav,
                           const TargetSpec& target, const TruthPose& pose) {
  const Eigen::Matrix3d R_nav_from_body = geometry::RotationNavFromBody(AttitudeOf(pose));
  switch (g.mode) {
    case GimbalMode::kPointAt: {
      const Eigen::Vector3d p = g.aim == GimbalAim::kGoi      ? goi_in_nav
                                : g.aim == GimbalAim::kTarget ? target.PositionAt(pose.time_s)
                                                              : g.point_in_nav;
      return Clamped(g, AnglesAlong(R_nav_from_body.transpose() * (p - pose.p_in_nav)));
    }
    case GimbalMode::kHoldDepression: {
      // Stabilised: the depression below the local horizontal and the
      // azimuth from the heading, whatever the aircraft's pitch and roll.
      const double az = geometry::DegToRad(g.azimuth_deg) + pose.yaw_rad;
      const double dep = geometry::DegToRad(g.depression_deg);
      const Eigen::Vector3d d_in_nav(std::cos(dep) * std::cos(az), std::cos(dep) * std::sin(az),
                                     std::sin(dep));
      return Clamped(g, AnglesAlong(R_nav_from_body.transpose() * d_in_nav));
    }
    case GimbalMode::kSchedule:
      break;
  }
  return Clamped(g, Scheduled(g.schedule, pose.time_s));
}

// One servo move of an angle from `from` towards `to` by at most
// `max_step_rad`: exactly `to` when it is that near. `wrap`: a full-circle
// pan, which turns the short way (the difference wrapped to (-pi, pi]).
double Toward(double from, double to, double max_step_rad, bool wrap) {
  const double d = wrap ? geometry::WrapAngle(to - from) : to - from;
  if (std::fabs(d) <= max_step_rad) return to;
  const double next = from + std::copysign(max_step_rad, d);
  return wrap ? geometry::WrapAngle(next) : next;
}

GimbalAngles Toward(const GimbalAngles& from, const GimbalAngles& to, double max_step_rad,
                    bool pan_wraps) {
  return {Toward(from.pan_rad, to.pan_rad, max_step_rad, pan_wraps),
          Toward(from.tilt_rad, to.tilt_rad, max_step_rad, false)};
}

}  // namespace

GimbalAngles CommandedGimbalAngles(const Scenario& scenario, const TruthPose& pose) {
  return GimbalCommand(scenario.camera.gimbal, scenario.goi.p_in_nav, scenario.target, pose);
}

GimbalTrack::GimbalTrack(const Scenario& scenario)
    : gimbal_(scenario.camera.gimbal),
      goi_in_nav_(scenario.goi.p_in_nav),
      target_(scenario.target),
      max_rate_rad_s_(geometry::DegToRad(scenario.camera.gimbal.max_rate_deg_s)),
      pan_wraps_(gimbal_.pan_min_deg <= -180.0 && gimbal_.pan_max_deg >= 180.0) {
  if (scenario.camera.mount != CameraMountKind::kGimbal || !(max_rate_rad_s_ > 0.0)) return;
  const Trajectory trajectory(scenario.flight);
  // Steps to the end of the flight and one past it; Scenario::Check bounds
  // the count (kMaxGimbalServoSteps).
  const double steps = std::ceil(trajectory.duration_s() / kGimbalServoStepS);
  if (!(steps <= kMaxGimbalServoSteps)) {
    throw std::invalid_argument("GimbalTrack: the flight needs more than kMaxGimbalServoSteps");
  }
  const int n = static_cast<int>(steps) + 1;
  servo_.reserve(n + 1);
  servo_.push_back(Command(trajectory.At(0.0)));
  const double max_step_rad = max_rate_rad_s_ * kGimbalServoStepS;
  for (int i = 1; i <= n; ++i) {
    const double t = i * kGimbalServoStepS;
    servo_.push_back(Toward(servo_.back(), Command(trajectory.At(t)), max_step_rad, pan_wraps_));
  }
}

GimbalAngles GimbalTrack::Command(const TruthPose& pose) const {
  return GimbalCommand(gimbal_, goi_in_nav_, target_, pose);
}

GimbalAngles GimbalTrack::At(const TruthPose& pose) const {
  if (servo_.empty()) return Command(pose);
  const double t = pose.time_s;
  if (!(t > 0.0)) return servo_.front();
  const int last = static_cast<int>(servo_.size()) - 1;
  const double steps = std::floor(t / kGimbalServoStepS);
  int i = steps >= last ? last : static_cast<int>(steps);
  if (i > 0 && i * kGimbalServoStepS > t) --i;  // t / step rounded up onto the next step
  const double since_s = std::max(0.0, t - i * kGimbalServoStepS);
  return Toward(servo_[i], Command(pose), max_rate_rad_s_ * since_s, pan_wraps_);
}

GimbalAngles TrueGimbalAngles(const Scenario& scenario, const TruthPose& pose) {
  if (scenario.camera.gimbal.max_rate_deg_s > 0.0) return GimbalTrack(scenario).At(pose);
  return CommandedGimbalAngles(scenario, pose);
}

Eigen::Matrix3d TrueBodyFromCamera(const Scenario& scenario, const TruthPose& pose) {
  if (scenario.camera.mount != CameraMountKind::kGimbal) return BodyFromCamera(scenario.camera);
  return BodyFromGimbal(TrueGimbalAngles(scenario, pose));
}

Eigen::Matrix3d TrueBodyFromCamera(const Scenario& scenario, const GimbalTrack& track,
                                   const TruthPose& pose) {
  if (scenario.camera.mount != CameraMountKind::kGimbal) return BodyFromCamera(scenario.camera);
  return BodyFromGimbal(track.At(pose));
}

geometry::Rigid3d TruthNavFromCamera(const Scenario& scenario, double time_s) {
  const TruthPose pose = Trajectory(scenario.flight).At(time_s);
  return NavFromCamera(pose, TrueBodyFromCamera(scenario, pose));
}

geometry::Rigid3d TruthNavFromCamera(const Scenario& scenario, const GimbalTrack& track,
                                     double time_s) {
  const TruthPose pose = Trajectory(scenario.flight).At(time_s);
  return NavFromCamera(pose, TrueBodyFromCamera(scenario, track, pose));
}

std::optional<Eigen::Vector2d> ProjectFromNav(const CameraModel& camera,
                                              const geometry::Rigid3d& nav_from_camera,
                                              const Eigen::Vector3d& p_in_nav) {
  return camera.Project(nav_from_camera.InverseApply(p_in_nav));
}

}  // namespace geoloc::scenes
