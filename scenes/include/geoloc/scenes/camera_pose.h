#pragma once
// Where the camera is and when, written once for every frame source (the
// synthetic mode, both image backends, the sidecars): the camera frames of
// a flight, the mount, and the truth camera pose,
//   nav_from_camera = nav_from_body(truth attitude) * body_from_camera(mount),
// i.e. R_nav_from_camera = C_b^n * R_body_from_camera (paper eq (1)), with
// the camera's optical centre at the UAV position (docs/conventions.md).
#include <Eigen/Core>
#include <optional>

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

// A gimbal's TRUE pan and tilt at a truth pose (its time_s for a schedule):
// the mode's command clamped to the angle limits (docs/conventions.md, "Gimbal").
GimbalAngles TrueGimbalAngles(const Scenario& scenario, const TruthPose& pose);
// The true R_body_from_camera at a truth pose: the fixed mount's, or the
// gimbal's at TrueGimbalAngles.
Eigen::Matrix3d TrueBodyFromCamera(const Scenario& scenario, const TruthPose& pose);

// A point's pixel through the camera model (distortion included), when it
// lies in front of the camera; whether it is in the image is the caller's
// CameraModel::InImage.
std::optional<Eigen::Vector2d> ProjectFromNav(const CameraModel& camera,
                                              const geometry::Rigid3d& nav_from_camera,
                                              const Eigen::Vector3d& p_in_nav);

}  // namespace geoloc::scenes
