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

}  // namespace

GimbalAngles TrueGimbalAngles(const Scenario& scenario, const TruthPose& pose) {
  const GimbalSpec& g = scenario.camera.gimbal;
  const Eigen::Matrix3d R_nav_from_body = geometry::RotationNavFromBody(AttitudeOf(pose));
  switch (g.mode) {
    case GimbalMode::kPointAt: {
      const Eigen::Vector3d p = g.aim == GimbalAim::kGoi ? scenario.goi.p_in_nav
                                : g.aim == GimbalAim::kTarget
                                    ? scenario.target.PositionAt(pose.time_s)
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

Eigen::Matrix3d TrueBodyFromCamera(const Scenario& scenario, const TruthPose& pose) {
  if (scenario.camera.mount != CameraMountKind::kGimbal) return BodyFromCamera(scenario.camera);
  return BodyFromGimbal(TrueGimbalAngles(scenario, pose));
}

geometry::Rigid3d TruthNavFromCamera(const Scenario& scenario, double time_s) {
  const TruthPose pose = Trajectory(scenario.flight).At(time_s);
  return NavFromCamera(pose, TrueBodyFromCamera(scenario, pose));
}

std::optional<Eigen::Vector2d> ProjectFromNav(const CameraModel& camera,
                                              const geometry::Rigid3d& nav_from_camera,
                                              const Eigen::Vector3d& p_in_nav) {
  return camera.Project(nav_from_camera.InverseApply(p_in_nav));
}

}  // namespace geoloc::scenes
