#pragma once
// Relative altitude h of the UAV above the GOI from stereo over pairs of
// bearings: overflight, eqs (10)-(11); loitering, eqs (12)-(14).
#include <Eigen/Core>
#include <string>
#include <vector>

#include "geoloc/estimator/bearing.h"
#include "geoloc/estimator/status.h"

namespace geoloc::estimator {

struct RelativeAltitudeResult {
  Status status = Status::kOk;
  std::string message;
  double h_m = 0.0;                   // mean over pairs of h = z_p - z_v (paper sign, < 0 below)
  double reference_down_m = 0.0;      // UAV down coordinate that h is measured from
  double h_spread_m = 0.0;            // standard deviation of h over the pairs, metres
  double baseline_threshold_m = 0.0;  // D_pt (10) or S_pt (12), metres
  int pairs_used = 0;                 // m (overflight) or m_1 (loiter)
  int pairs_rejected = 0;     // over the threshold but degenerate (parallel rays, no disparity)
  int bearings_rejected = 0;  // rays that cannot be rectified (above the horizon)
};

// How a tilted forward camera becomes the nonverged pair of Fig. 2: each view
// is rectified to a virtual level camera looking straight down, its image x
// along the track. The paper does not say which attitude to use.
enum class OverflightRectification {
  kMountOnly,         // the body taken as level: only R_body_from_camera
  kMeasuredAttitude,  // the measured pitch and roll as well (yaw cancels)
};
const char* OverflightRectificationName(OverflightRectification r);

struct OverflightAltitudeOptions {
  double speed_mps = 3.44;   // V of eq (10), metres/second
  double gps_rate_hz = 4.0;  // f_GPS of eq (10), hertz
  int l1 = 0;                // eq (10) multiplier; 0 = int(N/2) (paper)
  OverflightRectification rectification = OverflightRectification::kMountOnly;
  double min_disparity = 1e-6;  // pairs with a smaller rectified disparity are rejected, unitless
  std::string Check() const;    // empty when valid
};

// Eq (11) h = f T_N / d over every pair with T_N >= D_pt = l1 V / f_GPS,
// averaged. T_N is the GPS displacement along the track (the direction from
// the first to the last GPS fix), so the biased yaw does not enter.
RelativeAltitudeResult EstimateOverflightAltitude(const std::vector<Bearing>& bearings,
                                                  const Eigen::Matrix3d& R_body_from_camera,
                                                  const OverflightAltitudeOptions& options);

struct LoiterAltitudeOptions {
  double speed_mps = 3.44;   // V of eq (12), metres/second
  double gps_rate_hz = 4.0;  // f_GPS of eq (12), hertz
  int l2 = 0;                // eq (12) multiplier; 0 = int(N/2)
  double min_ray_angle_rad = 1.0 * 3.14159265358979323846 / 180.0;  // parallel below, radians
  std::string Check() const;                                        // empty when valid
};

// Eqs (13)-(14) over every pair whose arc baseline S = V (t_j - t_i) is at
// least S_pt = l2 V / f_GPS, with the yaw corrected by `yaw_bias_rad`.
RelativeAltitudeResult EstimateLoiterAltitude(const std::vector<Bearing>& bearings,
                                              const Eigen::Matrix3d& R_body_from_camera,
                                              double yaw_bias_rad,
                                              const LoiterAltitudeOptions& options);

}  // namespace geoloc::estimator
