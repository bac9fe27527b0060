#pragma once
// Where the camera is and when, written once for every frame source (the
// synthetic mode, both image backends, the sidecars): the camera frames of
// a flight, the mount, and the truth camera pose,
//   nav_from_camera = nav_from_body(truth attitude) * body_from_camera(mount),
// i.e. R_nav_from_camera = C_b^n * R_body_from_camera (paper eq (1)), with
// the camera's optical centre at the UAV position (docs/conventions.md).
#include <Eigen/Core>
#include <optional>
#include <vector>

#include "geoloc/geometry/rigid3.h"
#include "geoloc/geometry/rotation.h"
#include "geoloc/scenes/camera_model.h"
#include "geoloc/scenes/scenario.h"
#include "geoloc/scenes/trajectory.h"

namespace geoloc::scenes {

// Camera frames of the flight: k = 0 .. FrameCount - 1 at FrameTime(k)
// (geometry::SampleCount and SampleTime at camera.frame_rate_hz).
int FrameCount(const Scenario& scenario);
double FrameTime(const Scenario& scenario, int frame);

// R_body_from_camera of a fixed mount (forward, side, fixed; camera_mount.h).
// A gimbal has none: it throws std::logic_error (use TrueBodyFromCamera).
Eigen::Matrix3d BodyFromCamera(const CameraSpec& camera);

// The truth attitude of a trajectory pose.
geometry::Attitude AttitudeOf(const TruthPose& pose);

// The camera at a truth pose, for a mount R_body_from_camera.
geometry::Rigid3d NavFromCamera(const TruthPose& pose, const Eigen::Matrix3d& R_body_from_camera);
// The same along the scenario's flight at time t (clamped to the flight),
// through the TRUE mount (TrueBodyFromCamera).
geometry::Rigid3d TruthNavFromCamera(const Scenario& scenario, double time_s);

// A gimbal's commanded pan and tilt at a truth pose (its time_s for a
// schedule): the mode's command clamped to the angle limits
// (docs/conventions.md, "Gimbal"). Without a rate limit, the true angles.
GimbalAngles CommandedGimbalAngles(const Scenario& scenario, const TruthPose& pose);

// A gimbal's TRUE angles over one flight. Without a rate limit
// (camera.gimbal.max_rate_deg_s 0) they are the command. With one, the
// gimbal's servo starts on its command at t = 0 and at each step
// t_i = i * kGimbalServoStepS moves each angle towards the command at t_i by
// at most max_rate * kGimbalServoStepS (reaching it exactly when it is
// nearer); at a time t between steps, it moves from the step before by at
// most max_rate * (t - t_i) towards the command at t. The angles are so a
// function of t alone (integrated once, in the constructor), whatever the
// frames that sample them, never faster than the rate, and a command the
// rate can follow is the true angle to the bit. The pan turns the short way
// across +-180 deg when its limits are the whole circle (-180, 180), and
// within its limits otherwise (a gimbal with stops cannot turn through them).
class GimbalTrack {
 public:
  // Any scenario; only a gimbal's has angles. `scenario` must pass
  // Scenario::Check (its steps are bounded there).
  explicit GimbalTrack(const Scenario& scenario);
  // The true angles at `pose`, the flight's truth pose at pose.time_s (the
  // command is taken at it). Before t = 0 the angles are t = 0's.
  GimbalAngles At(const TruthPose& pose) const;
  bool rate_limited() const { return !servo_.empty(); }

 private:
  GimbalAngles Command(const TruthPose& pose) const;
  GimbalSpec gimbal_;
  Eigen::Vector3d goi_in_nav_ = Eigen::Vector3d::Zero();
  TargetSpec target_;  // aim: target follows it where it is (a moving one)
  double max_rate_rad_s_ = 0.0;
  bool pan_wraps_ = true;            // the pan limits are the whole circle
  std::vector<GimbalAngles> servo_;  // at t_i = i * kGimbalServoStepS; empty: unlimited
};

// A gimbal's TRUE pan and tilt at a truth pose: GimbalTrack(scenario).At(pose).
// With a rate limit this integrates the flight from t = 0 at every call:
// hold a GimbalTrack for more than one.
GimbalAngles TrueGimbalAngles(const Scenario& scenario, const TruthPose& pose);
// The true R_body_from_camera at a truth pose: the fixed mount's, or the
// gimbal's at TrueGimbalAngles (through `track`, GimbalTrack(scenario)).
Eigen::Matrix3d TrueBodyFromCamera(const Scenario& scenario, const TruthPose& pose);
Eigen::Matrix3d TrueBodyFromCamera(const Scenario& scenario, const GimbalTrack& track,
                                   const TruthPose& pose);
// TruthNavFromCamera through `track`, GimbalTrack(scenario).
geometry::Rigid3d TruthNavFromCamera(const Scenario& scenario, const GimbalTrack& track,
                                     double time_s);

// A point's pixel through the camera model (distortion included), when it
// lies in front of the camera; whether it is in the image is the caller's
// CameraModel::InImage.
std::optional<Eigen::Vector2d> ProjectFromNav(const CameraModel& camera,
                                              const geometry::Rigid3d& nav_from_camera,
                                              const Eigen::Vector3d& p_in_nav);

}  // namespace geoloc::scenes
