#include "geoloc/estimator/target_geolocation.h"

namespace geoloc::estimator {

TargetFix LocateTargetSingleShot(const Bearing& target_bearing,
                                 const Eigen::Matrix3d& R_body_from_camera,
                                 const GoiCalibration& calibration,
                                 const GeolocationEquationOptions& options) {
  TargetFix fix;
  // Eq (17): the target lies h hat below the UAV (h < 0 in the paper's up axis).
  const double plane_down = target_bearing.nav.p_in_nav.z() - calibration.h_m;
  const GeolocationLinearization g = LinearizeGeolocation(
      target_bearing, R_body_from_camera, plane_down, calibration.yaw_bias_rad, options);
  if (g.status != Status::kOk) {
    fix.status = g.status;
    fix.message = "target, eq (17): " + g.message;
    return fix;
  }
  fix.p_in_nav << g.F, calibration.goi_down_m();  // eq (18)
  return fix;
}

TargetFix LocateTargetUsualApproach(const Bearing& target_bearing,
                                    const Eigen::Matrix3d& R_body_from_camera, double target_down_m,
                                    const GeolocationEquationOptions& options) {
  TargetFix fix;
  const GeolocationLinearization g =
      LinearizeGeolocation(target_bearing, R_body_from_camera, target_down_m, 0.0, options);
  if (g.status != Status::kOk) {
    fix.status = g.status;
    fix.message = "target, usual approach: " + g.message;
    return fix;
  }
  fix.p_in_nav << g.F, target_down_m;
  return fix;
}

}  // namespace geoloc::estimator
