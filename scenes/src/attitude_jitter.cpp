// Band-limited attitude jitter as a sum of random tones (attitude_jitter.h).
#include "geoloc/scenes/attitude_jitter.h"

#include <cmath>

#include "geoloc/geometry/rotation.h"
#include "geoloc/random/random.h"

namespace geoloc::scenes {

AttitudeJitter::AttitudeJitter(const JitterSpec& spec) {
  if (!(spec.sigma_deg > 0.0)) return;
  amplitude_rad_ = geometry::DegToRad(spec.sigma_deg) * std::sqrt(2.0 / kJitterTones);
  for (std::uint64_t axis = 0; axis < 3; ++axis) {
    Random rng(spec.seed, axis, kJitterStream);
    // Draw order (frequency, then phase, tone by tone) is part of the
    // determinism contract: do not reorder.
    for (Tone& tone : tones_[axis]) {
      tone.omega_rad_per_s = 2.0 * M_PI * spec.bandwidth_hz * rng.Uniform();
      tone.phase_rad = 2.0 * M_PI * rng.Uniform();
    }
  }
}

Eigen::Vector3d AttitudeJitter::At(double time_s) const {
  Eigen::Vector3d out = Eigen::Vector3d::Zero();
  if (!enabled()) return out;
  for (int axis = 0; axis < 3; ++axis) {
    double sum = 0.0;
    for (const Tone& tone : tones_[axis])
      sum += std::cos(tone.omega_rad_per_s * time_s + tone.phase_rad);
    out[axis] = amplitude_rad_ * sum;
  }
  return out;
}

}  // namespace geoloc::scenes
