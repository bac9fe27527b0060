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

// Q_1, Q_2 of eqs (4)-(5) from the scenario's sensor sigmas; the pixel sigma
// becomes a normalised image sigma through fx and fy.
estimator::MeasurementNoise NoiseModelFor(const scenes::Scenario& scenario);

estimator::OverflightCalibrationOptions OverflightOptionsFor(const scenes::Scenario& scenario);
estimator::LoiterCalibrationOptions LoiterOptionsFor(const scenes::Scenario& scenario);

}  // namespace geoloc::harness
