#pragma once
// Sensor simulation for one run: GPS, baro and an AHRS whose yaw carries a
// constant bias plus white noise (eqs (4)-(5)), and pixel noise on the
// detections. Truth stays in TruthPose; only this class makes measurements.
//
// Determinism: every frame draws the same fixed sequence of numbers (nav,
// then GOI pixel, then target pixel) whether or not anything is in view, so
// run i of seed S sees the same noise whatever else changes or whichever
// thread runs it.
#include <Eigen/Core>
#include <cstdint>
#include <random>

#include "geoloc/estimator/bearing.h"
#include "geoloc/scenes/scenario.h"
#include "geoloc/scenes/trajectory.h"

namespace geoloc::harness {

struct FrameNoise {
  estimator::NavMeasurement nav;                                 // measured state at the frame
  Eigen::Vector2d goi_pixel_noise = Eigen::Vector2d::Zero();     // pixels
  Eigen::Vector2d target_pixel_noise = Eigen::Vector2d::Zero();  // pixels
};

class SensorSimulator {
 public:
  // The generator of run `run_index` of seed `seed`.
  SensorSimulator(const scenes::SensorSpec& sensors, std::uint64_t seed, std::uint64_t run_index);

  // Measurements at one frame, given its truth pose.
  FrameNoise Measure(const scenes::TruthPose& truth);

 private:
  double Gauss(double sigma);
  scenes::SensorSpec sensors_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

}  // namespace geoloc::harness
