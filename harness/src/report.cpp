#include "geoloc/harness/report.h"

#include <cstdio>
#include <string>

namespace geoloc::harness {
namespace {

// printf pads by bytes, not characters: pad labels (which may hold Greek
// letters) by their UTF-8 code-point count.
std::string PadLabel(const std::string& label, size_t width) {
  size_t chars = 0;
  for (unsigned char c : label) chars += (c & 0xC0) != 0x80;
  return label + std::string(chars < width ? width - chars : 0, ' ');
}

std::string Row(const std::string& label, const ErrorStats& e) {
  char buf[160];
  std::snprintf(buf, sizeof buf, " %8.2f | %8.2f | %8.2f | %8.2f |\n", e.rms, e.std, e.max, e.mean);
  return "  | " + PadLabel(label, 14) + " |" + buf;
}

const char* kHeader =
    "  | error          |      rms |        σ |      max |     mean |\n"
    "  |----------------|----------|----------|----------|----------|\n";

void Failures(std::ostream& os, const char* method, const MethodStats& m, int runs) {
  if (m.failures.empty()) return;
  os << "  " << method << ": " << (runs - m.succeeded) << " of " << runs << " runs failed:";
  for (const auto& [reason, count] : m.failures) os << " " << reason << " x" << count;
  os << "\n";
}

}  // namespace

void PrintMonteCarloTables(std::ostream& os, const MonteCarloResult& r) {
  const int n = r.options.runs;
  os << "Scenario " << r.scenario_name << " ("
     << (r.maneuver == scenes::Maneuver::kOverflight ? "overflight" : "loiter") << "), " << n
     << " Monte Carlo runs, seed " << r.options.seed << ", mean " << r.mean_goi_bearings
     << " GOI bearings per run\n\n";

  os << "Table II  single shot, usual approach (raw yaw, true target altitude), "
     << r.usual.succeeded << " runs\n"
     << kHeader << Row("north, m", r.usual.north_m) << Row("east, m", r.usual.east_m) << "\n";

  if (r.maneuver == scenes::Maneuver::kLoiter) {
    os << "Table III iteration of eq (16), run " << r.trace_run << "\n  | k       |";
    for (size_t k = 0; k < r.yaw_bias_trace_deg.size(); ++k) {
      char buf[32];
      std::snprintf(buf, sizeof buf, " %7zu |", k);
      os << buf;
    }
    os << "\n  | δψ, deg |";
    for (double y : r.yaw_bias_trace_deg) {
      char buf[32];
      std::snprintf(buf, sizeof buf, " %7.2f |", y);
      os << buf;
    }
    os << "\n\n";
  }

  os << "Table IV  relative altitude and yaw bias, " << r.paper.succeeded << " runs\n"
     << kHeader << Row("h, m", r.paper.h_m) << Row("δψ, deg", r.paper.yaw_bias_deg) << "\n";

  os << "Table V   single shot, paper's method, " << r.paper.succeeded << " runs\n"
     << kHeader << Row("north, m", r.paper.north_m) << Row("east, m", r.paper.east_m)
     << Row("up, m", r.paper.up_m) << "\n";

  Failures(os, "usual approach", r.usual, n);
  Failures(os, "paper's method", r.paper, n);
}

}  // namespace geoloc::harness
