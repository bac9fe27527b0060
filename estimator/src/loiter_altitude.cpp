#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <sstream>

#include "geoloc/estimator/geolocation_equation.h"
#include "geoloc/estimator/relative_altitude.h"

namespace geoloc::estimator {
namespace {

// True when the bearings' times are finite and never decrease.
bool TimeOrdered(const std::vector<Bearing>& bearings) {
  for (std::size_t i = 0; i < bearings.size(); ++i) {
    if (!std::isfinite(bearings[i].nav.time_s)) return false;
    if (i > 0 && bearings[i].nav.time_s < bearings[i - 1].nav.time_s) return false;
  }
  return true;
}

}  // namespace

std::string LoiterAltitudeOptions::Check() const {
  if (!(speed_mps > 0.0)) return "LoiterAltitudeOptions.speed_mps must be > 0";
  if (!(gps_rate_hz > 0.0)) return "LoiterAltitudeOptions.gps_rate_hz must be > 0";
  if (l2 < 0) return "LoiterAltitudeOptions.l2 must be >= 0 (0 = int(N/2))";
  if (!(min_ray_angle_rad > 0.0 && min_ray_angle_rad < M_PI / 2)) {
    return "LoiterAltitudeOptions.min_ray_angle_rad must be in (0, pi/2)";
  }
  return "";
}

RelativeAltitudeResult EstimateLoiterAltitude(const std::vector<Bearing>& bearings,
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
  // |J| < sin(min angle) is decided on |J|^2, without a square root per
  // pair, except within 1e-12 of the bound, where the square root decides
  // as before: sqrt is monotone and its rounding and that of min_sin^2 are
  // far inside the margin, so every pair is kept or rejected as it was.
  const double min_sin_sq = min_sin * min_sin;
  const double surely_parallel = min_sin_sq * (1.0 - 1e-12);
  const double surely_not = min_sin_sq * (1.0 + 1e-12);
  auto parallel = [&](double J_squared) {
    if (J_squared < surely_parallel) return true;
    if (J_squared >= surely_not) return false;
    return std::sqrt(J_squared) < min_sin;
  };

  // Every pair's arc baseline S = V (t_j - t_i) against S_pt, eq (12). On
  // a time-ordered flight (the usual case) S grows with j, also after
  // rounding (a difference and a product by V > 0 are monotone), so the
  // pairs of bearing i that pass are a suffix j >= first_j, found once per i
  // instead of testing all n^2 / 2 pairs; otherwise every pair is tested.
  const bool time_ordered = TimeOrdered(bearings);
  auto far_enough = [&](int i, int j) {
    const double S = options.speed_mps * (bearings[j].nav.time_s - bearings[i].nav.time_s);
    return !(S < out.baseline_threshold_m);
  };
  std::vector<double> squared_norms(n);
  for (int i = 0; i < n; ++i) squared_norms[i] = rays[i].squaredNorm();

  double sum = 0.0, sum_sq = 0.0, sum_ref = 0.0;
  int first_j = 1;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& dL = rays[i];
    const Eigen::Vector3d& OL = bearings[i].nav.p_in_nav;
    first_j = std::max(first_j, i + 1);
    if (time_ordered) {
      while (first_j < n && !far_enough(i, first_j)) ++first_j;
    }
    for (int j = time_ordered ? first_j : i + 1; j < n; ++j) {
      if (!time_ordered && !far_enough(i, j)) continue;
      const Eigen::Vector3d& dR = rays[j];
      const Eigen::Vector3d J = dL.cross(dR);  // the common perpendicular of Fig. 3
      const double J_squared = J.squaredNorm();
      if (parallel(J_squared)) {
        ++out.pairs_rejected;
        continue;
      }
      // Eq (13) in the navigation frame: a dL - b dR + c J = O_R - O_L (the
      // paper writes it in the left camera frame; a rotation changes
      // nothing). J is orthogonal to dL and dR, so the dot products with dL
      // and dR drop c and leave a 2 x 2 system,
      //   a dL.dL - b dL.dR = dL.d,   a dL.dR - b dR.dR = dR.d,
      // whose determinant is -|J|^2 (Lagrange's identity); Cramer's rule
      // gives a and b (c is not needed: eq (14) uses the two feet only).
      const Eigen::Vector3d& OR = bearings[j].nav.p_in_nav;
      const Eigen::Vector3d d = OR - OL;
      const double LR = dL.dot(dR);
      const double Ld = dL.dot(d);
      const double Rd = dR.dot(d);
      const double a = (squared_norms[j] * Ld - LR * Rd) / J_squared;
      const double b = (LR * Ld - squared_norms[i] * Rd) / J_squared;
      if (!(a > 0.0 && b > 0.0)) {  // the rays meet behind a camera
        ++out.pairs_rejected;
        continue;
      }
      // Eq (14): h is the up component of the midpoint GOI' relative to O_L.
      const double mid_down = 0.5 * (OL.z() + a * dL.z() + OR.z() + b * dR.z());
      const double h = -(mid_down - OL.z());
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

}  // namespace geoloc::estimator
