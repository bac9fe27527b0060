#include "geoloc/scenes/camera_pose.h"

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

geometry::Rigid3d TruthNavFromCamera(const Scenario& scenario, double time_s) {
  return NavFromCamera(Trajectory(scenario.flight).At(time_s), BodyFromCamera(scenario.camera));
}

std::optional<Eigen::Vector2d> ProjectFromNav(const CameraModel& camera,
                                              const geometry::Rigid3d& nav_from_camera,
                                              const Eigen::Vector3d& p_in_nav) {
  return camera.Project(nav_from_camera.InverseApply(p_in_nav));
}

}  // namespace geoloc::scenes
