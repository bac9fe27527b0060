#pragma once
// Error statistics in the paper's shape (Tables II, IV, V): rms, sigma, max.
#include <vector>

namespace geoloc::harness {

struct ErrorStats {
  int count = 0;      // samples summarised
  double rms = 0.0;   // sqrt(mean(e^2))
  double mean = 0.0;  // mean(e): the bias
  double std = 0.0;   // sample standard deviation about the mean (n - 1)
  double max = 0.0;   // max |e|
};

// All zeros with count 0 for an empty input (never NaN).
ErrorStats Summarize(const std::vector<double>& errors);

}  // namespace geoloc::harness
