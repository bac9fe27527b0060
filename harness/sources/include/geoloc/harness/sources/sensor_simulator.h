#pragma once
// Sensor simulation for one run. GPS, baro and AHRS are sampled at
// sensors.gps_rate_hz (eqs (4)-(5): white noise, the AHRS yaw with a constant
// bias); the navigation state of a camera frame is interpolated from those
// samples to the frame's time, so camera and GPS rates are independent.
// Pixel noise is drawn per frame from its own stream. Truth stays in
// scenes::TruthPose; only this file makes measurements.
//
// Determinism: every noise stream is its own geoloc::Random (random.h, the
// generator the renderer's sensor uses too) keyed by (seed, run index,
// stream), never by a thread, and draws in a fixed order, so run i of seed S
// sees the same noise whatever the thread count and standard library, and a
// run's noise depends on the seed and the run index alone.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "geoloc/estimator/bearing.h"
#include "geoloc/random/random.h"
#include "geoloc/scenes/scenario.h"
#include "geoloc/scenes/trajectory.h"

namespace geoloc::harness {

// The independent noise streams of one run. Each value is >= 2^32, so that
// no (seed, run, stream) key is ever a renderer sensor row's (render seed,
// frame, row) key (random.h).
enum class NoiseStream : std::uint64_t {
  kGps = 0x4E4F495300000000ull,  // "NOIS" << 32 | 0: GPS north, east
  kBaro,                         // baro down
  kAhrs,                         // AHRS yaw, pitch, roll
  kPixel,                        // detection noise: GOI u, v, then target u, v, every frame
  // Gimbal angle report of frame k: stream kGimbalFrame0 + k (k < kMaxFrames
  // < 2^20), pan then tilt, so a frame's report depends on (seed, run, k) alone.
  kGimbalFrame0 = 0x4E4F495300100000ull,
  // Detection noise of scenario.other_targets[j]: stream kOtherTarget0 + j
  // (j < kMaxTargets), u then v every frame, so adding a target changes no
  // other target's draws.
  kOtherTarget0 = 0x4E4F495300200000ull,
};

// The generator of stream `stream` of run `run_index` of seed `seed`.
Random RunRandom(std::uint64_t seed, std::uint64_t run_index, NoiseStream stream);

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

// The gimbal angles the gimbal reports at frame k (what the estimator gets):
// true + bias + N(0, sigma^2) per axis (scenes::GimbalReportSpec).
scenes::GimbalAngles ReportedGimbalAngles(const scenes::GimbalReportSpec& report,
                                          const scenes::GimbalAngles& truth, std::uint64_t seed,
                                          std::uint64_t run_index, int frame);

// Per-frame detection noise, N(0, sigma_px^2) on each pixel axis.
class PixelNoise {
 public:
  PixelNoise(double sigma_px, std::uint64_t seed, std::uint64_t run_index,
             NoiseStream stream = NoiseStream::kPixel);
  Eigen::Vector2d Draw();

 private:
  double sigma_px_;
  Random rng_;
};

}  // namespace geoloc::harness
