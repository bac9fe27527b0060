#include "geoloc/geometry/frame_timing.h"

#include <cmath>

namespace geoloc::geometry {

int SampleCount(double duration_s, double rate_hz) {
  return static_cast<int>(std::floor(duration_s * rate_hz + 1e-9)) + 1;
}

double SampleTime(int k, double rate_hz) { return k / rate_hz; }

}  // namespace geoloc::geometry
