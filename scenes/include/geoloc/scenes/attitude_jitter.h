#pragma once
// A seeded, deterministic small random perturbation of the true attitude
// (`flight.jitter`, docs/scenario-format.md): airframe vibration and
// autopilot wobble that the AHRS then measures, as it measures the rest of
// the truth (eq (5)).
//
// Each axis (yaw, pitch, roll) is a sum of kJitterTones sinusoids,
//   delta(t) = sigma sqrt(2 / K) sum_k cos(2 pi f_k t + phi_k),
// f_k uniform in (0, bandwidth_hz], phi_k uniform in [0, 2 pi), drawn from
// geoloc::Random keyed (seed, axis, kJitterStream). A function of time and
// seed alone, so it is the same whatever order or thread asks for it, and
// continuous, so motion blur and interpolation see a smooth attitude. Each
// tone has mean 0 over its random phase and mean square 1/2, so delta has
// zero mean and rms sigma over seeds at any time, and over time within a
// flight that spans many periods of the tones.
#include <Eigen/Core>
#include <array>
#include <cstdint>

#include "geoloc/scenes/scenario.h"

namespace geoloc::scenes {

inline constexpr int kJitterTones = 16;
inline constexpr std::uint64_t kJitterStream = 0x4A49545400000000ull;  // "JITT" << 32

class AttitudeJitter {
 public:
  explicit AttitudeJitter(const JitterSpec& spec);
  bool enabled() const { return amplitude_rad_ > 0.0; }
  // Offsets (yaw, pitch, roll) in radians at `time_s`; zero when disabled.
  Eigen::Vector3d At(double time_s) const;

 private:
  struct Tone {
    double omega_rad_per_s = 0.0;
    double phase_rad = 0.0;
  };
  double amplitude_rad_ = 0.0;  // sigma sqrt(2 / K)
  std::array<std::array<Tone, kJitterTones>, 3> tones_{};
};

}  // namespace geoloc::scenes
