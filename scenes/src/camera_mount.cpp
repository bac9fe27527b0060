#include "geoloc/scenes/camera_mount.h"

#include <cmath>
#include <sstream>

#include "geoloc/geometry/rotation.h"
#include "geoloc/scenes/message_number.h"

namespace geoloc::scenes {
namespace {

std::string Num(double value) { return MessageNumber(value, 10); }

// cos and sin of an angle in degrees, exact at multiples of 90 degrees (where
// std::cos(M_PI / 2) is 6e-17, not 0), so that a fixed mount at azimuth 90
// reproduces the side preset's matrix to the bit.
void CosSinDeg(double deg, double* c, double* s) {
  const double quarter = deg / 90.0;
  if (std::isfinite(quarter) && quarter == std::floor(quarter) && std::fabs(quarter) < 1e9) {
    const long q = static_cast<long>(quarter) % 4;
    const long r = q < 0 ? q + 4 : q;
    static constexpr double kCos[4] = {1.0, 0.0, -1.0, 0.0};
    static constexpr double kSin[4] = {0.0, 1.0, 0.0, -1.0};
    *c = kCos[r];
    *s = kSin[r];
    return;
  }
  const double rad = geometry::DegToRad(deg);
  *c = std::cos(rad);
  *s = std::sin(rad);
}

Eigen::Matrix3d RzDeg(double deg) {
  double c = 0.0, s = 0.0;
  CosSinDeg(deg, &c, &s);
  Eigen::Matrix3d r;
  r << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return r;
}

}  // namespace

Eigen::Matrix3d BodyFromFixedMount(double azimuth_deg, double depression_deg, double roll_deg) {
  // The forward mount (geometry::RotationBodyFromCamera: optical axis along
  // body x depressed by beta, image x = body y) turned about body down by the
  // azimuth, the camera turned about its own optical axis by the roll.
  const Eigen::Matrix3d forward = geometry::RotationBodyFromCamera(
      geometry::CameraMount::kForward, geometry::DegToRad(depression_deg));
  if (roll_deg == 0.0) return RzDeg(azimuth_deg) * forward;
  return RzDeg(azimuth_deg) * forward * RzDeg(roll_deg);
}

Eigen::Matrix3d BodyFromGimbal(const GimbalAngles& angles) {
  return BodyFromFixedMount(geometry::RadToDeg(angles.pan_rad), geometry::RadToDeg(angles.tilt_rad),
                            0.0);
}

std::string GimbalSpec::Check() const {
  auto finite = [](double v) { return std::isfinite(v); };
  if (!(finite(pan_min_deg) && finite(pan_max_deg) && pan_min_deg >= -180.0 &&
        pan_max_deg <= 180.0 && pan_min_deg < pan_max_deg)) {
    return "camera.gimbal.pan_min_deg and pan_max_deg must satisfy -180 <= pan_min_deg < "
           "pan_max_deg <= 180 degrees (got " +
           Num(pan_min_deg) + ", " + Num(pan_max_deg) + ")";
  }
  if (!(finite(tilt_min_deg) && finite(tilt_max_deg) && tilt_min_deg >= -90.0 &&
        tilt_max_deg <= 90.0 && tilt_min_deg < tilt_max_deg)) {
    return "camera.gimbal.tilt_min_deg and tilt_max_deg must satisfy -90 <= tilt_min_deg < "
           "tilt_max_deg <= 90 degrees (got " +
           Num(tilt_min_deg) + ", " + Num(tilt_max_deg) + ")";
  }
  if (!(finite(max_rate_deg_s) && max_rate_deg_s >= 0.0 && max_rate_deg_s <= kMaxGimbalRateDegS)) {
    return "camera.gimbal.max_rate_deg_s must be in [0, " + Num(kMaxGimbalRateDegS) +
           "] deg/s (0 = unlimited; got " + Num(max_rate_deg_s) + ")";
  }
  if (mode == GimbalMode::kHoldDepression) {
    if (!(finite(depression_deg) && depression_deg > 0.0 && depression_deg <= 90.0)) {
      return "camera.gimbal.depression_deg must be in (0, 90] degrees (got " + Num(depression_deg) +
             ")";
    }
    if (!(finite(azimuth_deg) && std::fabs(azimuth_deg) <= 360.0)) {
      return "camera.gimbal.azimuth_deg must be in [-360, 360] degrees (got " + Num(azimuth_deg) +
             ")";
    }
  }
  if (mode == GimbalMode::kPointAt && aim == GimbalAim::kPoint && !point_in_nav.allFinite()) {
    return "camera.gimbal.point must be finite NED metres";
  }
  if (mode == GimbalMode::kSchedule) {
    if (schedule.empty() || schedule.size() > kMaxGimbalSchedule) {
      return "camera.gimbal.schedule needs 1 to " + std::to_string(kMaxGimbalSchedule) +
             " entries (got " + std::to_string(schedule.size()) + ")";
    }
    for (size_t i = 0; i < schedule.size(); ++i) {
      const GimbalScheduleEntry& e = schedule[i];
      const std::string at = "camera.gimbal.schedule[" + std::to_string(i) + "]";
      if (!(finite(e.time_s) && e.time_s >= 0.0)) {
        return at + ".time_s must be >= 0 seconds (got " + Num(e.time_s) + ")";
      }
      if (i > 0 && !(e.time_s > schedule[i - 1].time_s)) {
        return at + ".time_s must be after the entry before it (" + Num(schedule[i - 1].time_s) +
               " s); list the entries in increasing time";
      }
      if (!(finite(e.pan_deg) && e.pan_deg >= pan_min_deg && e.pan_deg <= pan_max_deg)) {
        return at + ".pan_deg must be within the pan limits [" + Num(pan_min_deg) + ", " +
               Num(pan_max_deg) + "] degrees (got " + Num(e.pan_deg) + ")";
      }
      if (!(finite(e.tilt_deg) && e.tilt_deg >= tilt_min_deg && e.tilt_deg <= tilt_max_deg)) {
        return at + ".tilt_deg must be within the tilt limits [" + Num(tilt_min_deg) + ", " +
               Num(tilt_max_deg) + "] degrees (got " + Num(e.tilt_deg) + ")";
      }
    }
  }
  const GimbalReportSpec& r = report;
  if (!(finite(r.bias_pan_deg) && std::fabs(r.bias_pan_deg) <= 30.0 && finite(r.bias_tilt_deg) &&
        std::fabs(r.bias_tilt_deg) <= 30.0)) {
    return "camera.gimbal.report.bias_pan_deg and bias_tilt_deg must be in [-30, 30] degrees";
  }
  if (!(finite(r.sigma_pan_deg) && r.sigma_pan_deg >= 0.0 && r.sigma_pan_deg <= 30.0 &&
        finite(r.sigma_tilt_deg) && r.sigma_tilt_deg >= 0.0 && r.sigma_tilt_deg <= 30.0)) {
    return "camera.gimbal.report.sigma_pan_deg and sigma_tilt_deg must be in [0, 30] degrees";
  }
  return "";
}

}  // namespace geoloc::scenes
