#pragma once
// The loiter altitude stage as it was before the closed-form solve: eqs
// (13)-(14) with a 3 x 3 partial-pivot LU per pair and every pair's
// baseline tested. Kept verbatim as the independent reference that
// loiter_altitude_test.cpp and bench/loiter_altitude_bench.cpp hold the
// closed form of estimator/src/loiter_altitude.cpp to.
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include "geoloc/estimator/geolocation_equation.h"
#include "geoloc/estimator/relative_altitude.h"

namespace geoloc::test {

using namespace geoloc::estimator;

inline RelativeAltitudeResult ReferenceLoiterAltitudeLu(const std::vector<Bearing>& bearings,
                                                        const Eigen::Matrix3d& R_body_from_camera,
                                                        double yaw_bias_rad,
                                                        const LoiterAltitudeOptions& options) {
  RelativeAltitudeResult out;
  if (const std::string bad = options.Check(); !bad.empty()) {
    out.status = Status::kInvalidInput;
    out.message = bad;
    return out;
  }
  const int n = static_cast<int>(bearings.size());
  if (n < 2) {
    out.status = Status::kTooFewBearings;
    out.message = "eq (14) needs at least 2 bearings; got " + std::to_string(n);
    return out;
  }
  // Rays in NED with psi = psi_measured - delta psi hat (the text after eq (14)).
  std::vector<Eigen::Vector3d> rays(n);
  for (int i = 0; i < n; ++i) {
    rays[i] = RayInNav(bearings[i], R_body_from_camera, yaw_bias_rad).normalized();
  }
  const int l2 = options.l2 > 0 ? options.l2 : n / 2;
  out.baseline_threshold_m = l2 * options.speed_mps / options.gps_rate_hz;  // eq (12)
  const double min_sin = std::sin(options.min_ray_angle_rad);

  double sum = 0.0, sum_sq = 0.0, sum_ref = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      // Arc baseline flown between the two views.
      const double S = options.speed_mps * (bearings[j].nav.time_s - bearings[i].nav.time_s);
      if (S < out.baseline_threshold_m) continue;
      const Eigen::Vector3d& dL = rays[i];
      const Eigen::Vector3d& dR = rays[j];
      const Eigen::Vector3d J = dL.cross(dR);  // the common perpendicular of Fig. 3
      if (J.norm() < min_sin) {
        ++out.pairs_rejected;
        continue;
      }
      // Eq (13) in the navigation frame: a dL - b dR + c J = O_R - O_L. The
      // paper writes it in the left camera frame; a rotation changes nothing.
      const Eigen::Vector3d& OL = bearings[i].nav.p_in_nav;
      const Eigen::Vector3d& OR = bearings[j].nav.p_in_nav;
      Eigen::Matrix3d M;
      M << dL, -dR, J;
      const Eigen::Vector3d abc = M.partialPivLu().solve(OR - OL);
      if (!(abc.x() > 0.0 && abc.y() > 0.0)) {  // the rays meet behind a camera
        ++out.pairs_rejected;
        continue;
      }
      // Eq (14): h is the up component of the midpoint GOI' relative to O_L.
      const Eigen::Vector3d mid = 0.5 * (OL + abc.x() * dL + OR + abc.y() * dR);
      const double h = -(mid.z() - OL.z());
      ++out.pairs_used;
      sum += h;
      sum_sq += h * h;
      sum_ref += OL.z();
    }
  }
  if (out.pairs_used == 0) {
    out.status = Status::kNoStereoPair;
    std::ostringstream m;
    m << "eq (12): no pair of the " << n
      << " bearings has an arc baseline of at least S_pt = " << out.baseline_threshold_m
      << " m (l2 = " << l2 << ") and rays that triangulate (" << out.pairs_rejected
      << " rejected as parallel or behind); lower l2 or fly a longer arc";
    out.message = m.str();
    return out;
  }
  out.h_m = sum / out.pairs_used;
  out.h_spread_m = std::sqrt(std::max(0.0, sum_sq / out.pairs_used - out.h_m * out.h_m));
  out.reference_down_m = sum_ref / out.pairs_used;
  return out;
}

}  // namespace geoloc::test
