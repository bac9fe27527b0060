#include "geoloc/harness/sensor_simulator.h"

#include "geoloc/estimator/rotation.h"

namespace geoloc::harness {

using estimator::DegToRad;

namespace {
std::mt19937_64 MakeRng(std::uint64_t seed, std::uint64_t run_index) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(run_index),
                    static_cast<std::uint32_t>(run_index >> 32), 0x9e3779b9u};
  return std::mt19937_64(seq);
}
}  // namespace

SensorSimulator::SensorSimulator(const scenes::SensorSpec& sensors, std::uint64_t seed,
                                 std::uint64_t run_index)
    : sensors_(sensors), rng_(MakeRng(seed, run_index)) {}

double SensorSimulator::Gauss(double sigma) { return sigma * normal_(rng_); }

FrameNoise SensorSimulator::Measure(const scenes::TruthPose& truth) {
  FrameNoise f;
  f.nav.time_s = truth.time_s;
  // Draw order is part of the determinism contract: do not reorder.
  const double dn = Gauss(sensors_.sigma_horizontal_m);
  const double de = Gauss(sensors_.sigma_horizontal_m);
  const double dd = Gauss(sensors_.sigma_baro_m);
  const double dyaw = Gauss(DegToRad(sensors_.sigma_yaw_deg));
  const double dpitch = Gauss(DegToRad(sensors_.sigma_pitch_deg));
  const double droll = Gauss(DegToRad(sensors_.sigma_roll_deg));
  f.nav.p_in_nav = truth.p_in_nav + Eigen::Vector3d(dn, de, dd);
  // Eq (5): z_2 = psi + delta psi + w_2.
  f.nav.attitude.yaw_rad =
      estimator::WrapAngle(truth.yaw_rad + DegToRad(sensors_.yaw_bias_deg) + dyaw);
  f.nav.attitude.pitch_rad = truth.pitch_rad + dpitch;
  f.nav.attitude.roll_rad = truth.roll_rad + droll;
  const double gu = Gauss(sensors_.sigma_px), gv = Gauss(sensors_.sigma_px);
  const double tu = Gauss(sensors_.sigma_px), tv = Gauss(sensors_.sigma_px);
  f.goi_pixel_noise = {gu, gv};
  f.target_pixel_noise = {tu, tv};
  return f;
}

}  // namespace geoloc::harness
