#include "geoloc/harness/evaluation/statistics.h"

#include <algorithm>
#include <cmath>

namespace geoloc::harness {

ErrorStats Summarize(const std::vector<double>& e) {
  ErrorStats s;
  s.count = static_cast<int>(e.size());
  if (e.empty()) return s;
  double sum = 0.0, sum_sq = 0.0;
  for (double x : e) {
    sum += x;
    sum_sq += x * x;
    s.max = std::max(s.max, std::abs(x));
  }
  s.mean = sum / s.count;
  s.rms = std::sqrt(sum_sq / s.count);
  if (s.count > 1) {
    double ss = 0.0;
    for (double x : e) ss += (x - s.mean) * (x - s.mean);
    s.std = std::sqrt(ss / (s.count - 1));
  }
  return s;
}

}  // namespace geoloc::harness
