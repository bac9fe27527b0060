#pragma once
// Sensor simulation for one run. GPS, baro and AHRS are sampled at
// sensors.gps_rate_hz (eqs (4)-(5): white noise, the AHRS yaw with a constant
// bias); the navigation state of a camera frame is interpolated from those
// samples to the frame's time, so camera and GPS rates are independent.
// Pixel noise is drawn per frame from its own stream. Truth stays in
// scenes::TruthPose; only this file makes measurements.
//
// Determinism: the run's generators are seeded from (seed, run index,
// stream), never from a thread, and each draws in a fixed order, so run i of
// seed S sees the same noise whatever the thread count.
#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "geoloc/estimator/bearing.h"
#include "geoloc/scenes/scenario.h"
#include "geoloc/scenes/trajectory.h"

namespace geoloc::harness {

// Measured navigation samples in time order, interpolated linearly (yaw along
// the shorter arc); clamped to the first and last sample outside their span.
class NavTimeline {
 public:
  explicit NavTimeline(std::vector<estimator::NavMeasurement> samples);
  estimator::NavMeasurement At(double time_s) const;
  const std::vector<estimator::NavMeasurement>& samples() const { return samples_; }

 private:
  std::vector<estimator::NavMeasurement> samples_;
};

// GPS/baro/AHRS samples at sensors.gps_rate_hz over the whole trajectory.
NavTimeline SimulateNavigation(const scenes::Trajectory& trajectory,
                               const scenes::SensorSpec& sensors, std::uint64_t seed,
                               std::uint64_t run_index);

// Per-frame detection noise, N(0, sigma_px^2) on each pixel axis.
class PixelNoise {
 public:
  PixelNoise(double sigma_px, std::uint64_t seed, std::uint64_t run_index);
  Eigen::Vector2d Draw();

 private:
  double sigma_px_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
};

// The generator of stream `stream` of run `run_index` of seed `seed`.
std::mt19937_64 MakeRunRng(std::uint64_t seed, std::uint64_t run_index, std::uint32_t stream);

}  // namespace geoloc::harness
