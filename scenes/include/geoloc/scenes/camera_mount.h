#pragma once
// The camera mount of a scenario (`camera.mount`, docs/scenario-format.md):
// a fixed mount (azimuth, depression, roll; `forward` and `side` are its
// presets) or a gimbal whose pan and tilt follow a mode. Angle conventions:
// docs/conventions.md, "Camera frame c and the mount" and "Gimbal".
#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

namespace geoloc::scenes {

enum class CameraMountKind {
  kForward,  // preset: fixed, azimuth 0 (looks ahead)
  kSide,     // preset: fixed, azimuth 90 deg (starboard, right)
  kFixed,    // azimuth_deg, depression_deg, roll_deg
  kGimbal,   // camera.gimbal
};

inline constexpr std::size_t kMaxGimbalSchedule = 10000;  // camera.gimbal.schedule entries
// A rate-limited gimbal (camera.gimbal.max_rate_deg_s > 0) is followed from
// t = 0 on this fixed step (camera_pose.h, GimbalTrack), at most
// kMaxGimbalServoSteps of them over a flight (10000 s).
inline constexpr double kGimbalServoStepS = 0.01;        // seconds
inline constexpr double kMaxGimbalServoSteps = 1000000;  // steps over one flight
inline constexpr double kMaxGimbalRateDegS = 100000.0;   // camera.gimbal.max_rate_deg_s, deg/s

// What the gimbal's pan and tilt do over the flight.
enum class GimbalMode {
  kPointAt,         // the optical axis through a ground point, every frame
  kHoldDepression,  // a depression below the local horizontal, an azimuth from the heading
  kSchedule,        // pan and tilt linearly interpolated in a time table
};
enum class GimbalAim { kGoi, kTarget, kPoint };  // point_at: what the axis goes through

struct GimbalScheduleEntry {
  double time_s = 0.0;     // seconds from the start of the flight
  double pan_deg = 0.0;    // degrees, clockwise from body x seen from above
  double tilt_deg = 45.0;  // degrees below the body x-y plane
};

// The gimbal's angle report, what the estimator gets: reported = true +
// bias + N(0, sigma^2), per axis, drawn per frame (harness/sensor_simulator.h).
struct GimbalReportSpec {
  double bias_pan_deg = 0.0;    // constant pan bias, degrees
  double bias_tilt_deg = 0.0;   // constant tilt bias, degrees
  double sigma_pan_deg = 0.0;   // pan white noise, 1 sigma, degrees
  double sigma_tilt_deg = 0.0;  // tilt white noise, 1 sigma, degrees
};

struct GimbalSpec {
  GimbalMode mode = GimbalMode::kHoldDepression;
  GimbalAim aim = GimbalAim::kGoi;                         // point_at only
  Eigen::Vector3d point_in_nav = Eigen::Vector3d::Zero();  // point_at, aim: point; NED metres
  double azimuth_deg = 0.0;  // hold_depression: from the heading, clockwise seen from above, deg
  double depression_deg = 45.0;  // hold_depression: below the local horizontal, degrees
  std::vector<GimbalScheduleEntry> schedule;  // schedule: times strictly increasing
  double pan_min_deg = -180.0;  // pan limit, degrees; the commanded pan is clamped to it
  double pan_max_deg = 180.0;
  double tilt_min_deg = 0.0;  // tilt limit, degrees; the commanded tilt is clamped to it
  double tilt_max_deg = 90.0;
  // Slew-rate limit of pan and tilt, each, degrees/second: the true angles
  // follow the command (after the limits above) no faster than this
  // (camera_pose.h, GimbalTrack). 0 = unlimited: the true angles are the
  // command.
  double max_rate_deg_s = 0.0;
  GimbalReportSpec report;
  // Empty when valid; otherwise which camera.gimbal.KEY is wrong and how to fix it.
  std::string Check() const;
};

// A gimbal's two angles, radians (docs/conventions.md, "Gimbal").
struct GimbalAngles {
  double pan_rad = 0.0;   // about body down, clockwise seen from above; 0 = along body x
  double tilt_rad = 0.0;  // optical axis below the body x-y plane; pi/2 = nadir
};

// R_body_from_camera of a fixed mount: Rz(azimuth) * forward(depression) *
// Rz(roll), the last about the optical axis (docs/conventions.md). Angles at
// multiples of 90 degrees use exact cosines and sines, so azimuth 90 deg is
// the `side` preset to the bit and azimuth 0 the `forward` one.
Eigen::Matrix3d BodyFromFixedMount(double azimuth_deg, double depression_deg, double roll_deg);

// R_body_from_camera of a gimbal at `angles`: the fixed mount at azimuth =
// pan, depression = tilt, roll 0.
Eigen::Matrix3d BodyFromGimbal(const GimbalAngles& angles);

}  // namespace geoloc::scenes
