#include <cmath>
#include <sstream>

#include "geoloc/estimator/relative_altitude.h"

namespace geoloc::estimator {

const char* OverflightRectificationName(OverflightRectification r) {
  return r == OverflightRectification::kMountOnly ? "mount_only" : "measured_attitude";
}

std::string OverflightAltitudeOptions::Check() const {
  if (!(speed_mps > 0.0)) return "OverflightAltitudeOptions.speed_mps must be > 0";
  if (!(gps_rate_hz > 0.0)) return "OverflightAltitudeOptions.gps_rate_hz must be > 0";
  if (l1 < 0) return "OverflightAltitudeOptions.l1 must be >= 0 (0 = int(N/2))";
  if (!(min_disparity > 0.0)) return "OverflightAltitudeOptions.min_disparity must be > 0";
  return "";
}

RelativeAltitudeResult EstimateOverflightAltitude(const std::vector<Bearing>& bearings,
                                                  const Eigen::Matrix3d& R_body_from_camera,
                                                  const OverflightAltitudeOptions& options) {
  RelativeAltitudeResult out;
  if (const std::string bad = options.Check(); !bad.empty()) {
    out.status = Status::kInvalidInput;
    out.message = bad;
    return out;
  }
  const int n = static_cast<int>(bearings.size());
  if (n < 2) {
    out.status = Status::kTooFewBearings;
    out.message = "eq (11) needs at least 2 bearings; got " + std::to_string(n);
    return out;
  }
  const Eigen::Vector2d track =
      bearings.back().nav.p_in_nav.head<2>() - bearings.front().nav.p_in_nav.head<2>();
  if (!(track.norm() > 0.0)) {
    out.status = Status::kNoStereoPair;
    out.message = "eq (11): the UAV did not move between the first and last bearing";
    return out;
  }
  const Eigen::Vector2d along = track.normalized();

  // Rectified along-track image coordinate a = r_x / r_z of a virtual level
  // camera looking down (x along the track): a = (x_p - x_v) / depth.
  std::vector<double> a(n, 0.0);
  std::vector<bool> ok(n, false);
  for (int i = 0; i < n; ++i) {
    const Bearing& b = bearings[i];
    Eigen::Vector3d r =
        MountOf(b, R_body_from_camera) * Eigen::Vector3d(b.xy_image.x(), b.xy_image.y(), 1.0);
    if (options.rectification == OverflightRectification::kMeasuredAttitude) {
      geometry::Attitude level = b.nav.attitude;
      level.yaw_rad = 0.0;  // heading-aligned view: only pitch and roll rotate it
      r = geometry::RotationNavFromBody(level) * r;
    }
    if (r.z() > 1e-9) {
      a[i] = r.x() / r.z();
      ok[i] = true;
    } else {
      ++out.bearings_rejected;
    }
  }

  const int l1 = options.l1 > 0 ? options.l1 : n / 2;
  out.baseline_threshold_m = l1 * options.speed_mps / options.gps_rate_hz;  // eq (10)
  double sum = 0.0, sum_sq = 0.0, sum_ref = 0.0;
  for (int i = 0; i < n; ++i) {
    if (!ok[i]) continue;
    for (int j = i + 1; j < n; ++j) {
      if (!ok[j]) continue;
      const double T = (bearings[j].nav.p_in_nav.head<2>() - bearings[i].nav.p_in_nav.head<2>())
                           .dot(along);  // T_N along the track
      if (T < out.baseline_threshold_m) continue;
      const double d = a[i] - a[j];  // disparity; the later view sees the GOI closer
      if (!(d > options.min_disparity)) {
        ++out.pairs_rejected;
        continue;
      }
      const double h = -T / d;  // eq (11) with f = 1; negative: the GOI is below
      ++out.pairs_used;
      sum += h;
      sum_sq += h * h;
      sum_ref += 0.5 * (bearings[i].nav.p_in_nav.z() + bearings[j].nav.p_in_nav.z());
    }
  }
  if (out.pairs_used == 0) {
    out.status = Status::kNoStereoPair;
    std::ostringstream m;
    m << "eq (10): no pair of the " << n
      << " bearings has a baseline of at least D_pt = " << out.baseline_threshold_m
      << " m (l1 = " << l1 << ") and a positive disparity (" << out.pairs_rejected
      << " rejected); lower l1 or fly a longer track in view of the GOI";
    out.message = m.str();
    return out;
  }
  out.h_m = sum / out.pairs_used;
  out.h_spread_m = std::sqrt(std::max(0.0, sum_sq / out.pairs_used - out.h_m * out.h_m));
  out.reference_down_m = sum_ref / out.pairs_used;
  return out;
}

}  // namespace geoloc::estimator
