#pragma once
// Eqs (17)-(18): single-shot 3-D target geolocation, and the usual approach
// (eq (17) with the raw yaw and the true target altitude; Table II).
#include <Eigen/Core>
#include <string>

#include "geoloc/estimator/bearing.h"
#include "geoloc/estimator/geolocation_equation.h"
#include "geoloc/estimator/status.h"

namespace geoloc::estimator {

struct TargetFix {
  Status status = Status::kOk;
  std::string message;
  Eigen::Vector3d p_in_nav = Eigen::Vector3d::Zero();  // target, NED metres
};

// Eq (17) with psi = psi_measured - delta psi hat and the target h hat below
// the UAV; eq (18) z_t = h hat + z_v, with z_v the altitude h hat was
// measured from (calibration.reference_down_m), so that the baro noise of
// the single shot does not enter z_t (docs/conventions.md).
TargetFix LocateTargetSingleShot(const Bearing& target_bearing,
                                 const Eigen::Matrix3d& R_body_from_camera,
                                 const GoiCalibration& calibration,
                                 const GeolocationEquationOptions& options = {});

// The usual approach: eq (17) with the measured (biased) yaw and the target's
// known down coordinate, relative to the measured UAV altitude.
// Both: kInvalidInput when options.Check() fails, kRayAboveHorizon.
TargetFix LocateTargetUsualApproach(const Bearing& target_bearing,
                                    const Eigen::Matrix3d& R_body_from_camera, double target_down_m,
                                    const GeolocationEquationOptions& options = {});

}  // namespace geoloc::estimator
