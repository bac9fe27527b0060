#include "geoloc/harness/sources/sensor_simulator.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "geoloc/geometry/frame_timing.h"
#include "geoloc/geometry/rotation.h"

namespace geoloc::harness {

using geometry::DegToRad;

Random RunRandom(std::uint64_t seed, std::uint64_t run_index, NoiseStream stream) {
  return Random(seed, run_index, static_cast<std::uint64_t>(stream));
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
  Random gps = RunRandom(seed, run_index, NoiseStream::kGps);
  Random baro = RunRandom(seed, run_index, NoiseStream::kBaro);
  Random ahrs = RunRandom(seed, run_index, NoiseStream::kAhrs);
  // The GPS/AHRS samples' timing is the camera frames' (geometry/frame_timing.h).
  const int n = geometry::SampleCount(trajectory.duration_s(), sensors.gps_rate_hz);
  std::vector<estimator::NavMeasurement> samples;
  samples.reserve(n + 1);
  for (int j = 0; j < n + 1; ++j) {
    // One sample past the end, so that every frame lies between two samples.
    const double t = geometry::SampleTime(j, sensors.gps_rate_hz);
    const scenes::TruthPose truth = trajectory.At(t);
    // Draw order within each stream is part of the determinism contract: do
    // not reorder.
    const double dn = sensors.sigma_horizontal_m * gps.Gaussian();
    const double de = sensors.sigma_horizontal_m * gps.Gaussian();
    const double dd = sensors.sigma_baro_m * baro.Gaussian();
    const double dyaw = DegToRad(sensors.sigma_yaw_deg) * ahrs.Gaussian();
    const double dpitch = DegToRad(sensors.sigma_pitch_deg) * ahrs.Gaussian();
    const double droll = DegToRad(sensors.sigma_roll_deg) * ahrs.Gaussian();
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

scenes::GimbalAngles ReportedGimbalAngles(const scenes::GimbalReportSpec& report,
                                          const scenes::GimbalAngles& truth, std::uint64_t seed,
                                          std::uint64_t run_index, int frame) {
  Random rng(
      seed, run_index,
      static_cast<std::uint64_t>(NoiseStream::kGimbalFrame0) + static_cast<std::uint64_t>(frame));
  const double pan_noise = rng.Gaussian();
  const double tilt_noise = rng.Gaussian();
  scenes::GimbalAngles r = truth;
  r.pan_rad += geometry::DegToRad(report.bias_pan_deg + report.sigma_pan_deg * pan_noise);
  r.tilt_rad += geometry::DegToRad(report.bias_tilt_deg + report.sigma_tilt_deg * tilt_noise);
  return r;
}

PixelNoise::PixelNoise(double sigma_px, std::uint64_t seed, std::uint64_t run_index,
                       NoiseStream stream)
    : sigma_px_(sigma_px), rng_(RunRandom(seed, run_index, stream)) {}

Eigen::Vector2d PixelNoise::Draw() {
  const double u = sigma_px_ * rng_.Gaussian();
  const double v = sigma_px_ * rng_.Gaussian();
  return {u, v};
}

}  // namespace geoloc::harness
