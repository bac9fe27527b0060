#pragma once
// Where the scenario's fields become the estimator's inputs: the noise model
// Q_1, Q_2, the camera mount, and the calibration options. One place, so the
// synthetic and rendered modes configure the estimator identically.
#include <Eigen/Core>

#include "geoloc/estimator/bearing.h"
#include "geoloc/estimator/calibration.h"
#include "geoloc/scenes/scenario.h"
#include "geoloc/scenes/trajectory.h"

namespace geoloc::harness {

// Q_1, Q_2 of eqs (4)-(5) that the estimators assume: the scenario's sensor
// sigmas, each replaced by estimator.noise_model's where that is set; the
// pixel sigma becomes a normalised image sigma through fx and fy. A gimbal
// adds its reported angles' noise (camera.gimbal.report's sigma_pan_deg,
// sigma_tilt_deg, or estimator.noise_model's); a fixed mount has none.
estimator::MeasurementNoise NoiseModelFor(const scenes::Scenario& scenario);

// The same from the sensors' and the gimbal report's own sigmas, the noise
// that is simulated: what the Cramer-Rao bound is of.
estimator::MeasurementNoise TrueNoiseModelFor(const scenes::Scenario& scenario);

estimator::OverflightCalibrationOptions OverflightOptionsFor(const scenes::Scenario& scenario);
estimator::LoiterCalibrationOptions LoiterOptionsFor(const scenes::Scenario& scenario);

}  // namespace geoloc::harness
