#include "geoloc/harness/sensor_simulator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "geoloc/geometry/rotation.h"

namespace geoloc::harness {

using geometry::DegToRad;

std::mt19937_64 MakeRunRng(std::uint64_t seed, std::uint64_t run_index, std::uint32_t stream) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed),
                    static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(run_index),
                    static_cast<std::uint32_t>(run_index >> 32),
                    stream,
                    0x9e3779b9u};
  return std::mt19937_64(seq);
}

NavTimeline::NavTimeline(std::vector<estimator::NavMeasurement> samples)
    : samples_(std::move(samples)) {
  if (samples_.empty()) throw std::invalid_argument("NavTimeline needs at least one sample");
}

estimator::NavMeasurement NavTimeline::At(double t) const {
  if (t <= samples_.front().time_s) return samples_.front();
  if (t >= samples_.back().time_s) return samples_.back();
  const auto hi = std::upper_bound(
      samples_.begin(), samples_.end(), t,
      [](double time, const estimator::NavMeasurement& s) { return time < s.time_s; });
  const estimator::NavMeasurement& b = *hi;
  const estimator::NavMeasurement& a = *(hi - 1);
  const double w = (t - a.time_s) / (b.time_s - a.time_s);
  if (w <= 0.0) return a;  // exactly on a sample: return it untouched
  estimator::NavMeasurement m;
  m.time_s = t;
  m.p_in_nav = (1.0 - w) * a.p_in_nav + w * b.p_in_nav;
  auto lerp_angle = [w](double x, double y) {
    return geometry::WrapAngle(x + w * geometry::WrapAngle(y - x));
  };
  m.attitude.yaw_rad = lerp_angle(a.attitude.yaw_rad, b.attitude.yaw_rad);
  m.attitude.pitch_rad = lerp_angle(a.attitude.pitch_rad, b.attitude.pitch_rad);
  m.attitude.roll_rad = lerp_angle(a.attitude.roll_rad, b.attitude.roll_rad);
  return m;
}

NavTimeline SimulateNavigation(const scenes::Trajectory& trajectory,
                               const scenes::SensorSpec& sensors, std::uint64_t seed,
                               std::uint64_t run_index) {
  std::mt19937_64 rng = MakeRunRng(seed, run_index, /*stream=*/0);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto gauss = [&](double sigma) { return sigma * normal(rng); };
  const double period = 1.0 / sensors.gps_rate_hz;
  const int n = static_cast<int>(std::floor(trajectory.duration_s() / period + 1e-9)) + 1;
  std::vector<estimator::NavMeasurement> samples;
  samples.reserve(n + 1);
  for (int j = 0; j < n + 1; ++j) {
    // One sample past the end, so that every frame lies between two samples.
    const double t = j * period;
    const scenes::TruthPose truth = trajectory.At(t);
    // Draw order is part of the determinism contract: do not reorder.
    const double dn = gauss(sensors.sigma_horizontal_m);
    const double de = gauss(sensors.sigma_horizontal_m);
    const double dd = gauss(sensors.sigma_baro_m);
    const double dyaw = gauss(geometry::DegToRad(sensors.sigma_yaw_deg));
    const double dpitch = gauss(geometry::DegToRad(sensors.sigma_pitch_deg));
    const double droll = gauss(geometry::DegToRad(sensors.sigma_roll_deg));
    estimator::NavMeasurement m;
    m.time_s = t;
    // The truth keeps moving past the end of the path only in time; At()
    // clamps its pose, which is what a hovering UAV would report.
    m.p_in_nav = truth.p_in_nav + Eigen::Vector3d(dn, de, dd);
    // Eq (5): z_2 = psi + delta psi + w_2.
    m.attitude.yaw_rad =
        geometry::WrapAngle(truth.yaw_rad + geometry::DegToRad(sensors.yaw_bias_deg) + dyaw);
    m.attitude.pitch_rad = truth.pitch_rad + dpitch;
    m.attitude.roll_rad = truth.roll_rad + droll;
    samples.push_back(m);
  }
  return NavTimeline(std::move(samples));
}

PixelNoise::PixelNoise(double sigma_px, std::uint64_t seed, std::uint64_t run_index)
    : sigma_px_(sigma_px), rng_(MakeRunRng(seed, run_index, /*stream=*/1)) {}

Eigen::Vector2d PixelNoise::Draw() {
  const double u = sigma_px_ * normal_(rng_);
  const double v = sigma_px_ * normal_(rng_);
  return {u, v};
}

}  // namespace geoloc::harness
