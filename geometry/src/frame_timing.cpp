#include "geoloc/geometry/frame_timing.h"

#include <cmath>

namespace geoloc::geometry {

int SampleCount(double duration_s, double rate_hz) {
  return static_cast<int>(std::floor(duration_s * rate_hz + 1e-9)) + 1;
}

double SampleTime(int k, double rate_hz) { return k / rate_hz; }

int NearestSample(double time_s, double rate_hz, int count) {
  // std::round: halves away from zero, the later sample for t >= 0.
  const double k = std::round(time_s * rate_hz);
  if (!(k > 0.0)) return 0;  // also NaN
  return k >= count - 1 ? count - 1 : static_cast<int>(k);
}

}  // namespace geoloc::geometry
