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

// Human names of the methods, for table titles.
std::string Title(const MethodStats& m) {
  if (m.name == "usual") return "usual approach (raw yaw, true target altitude)";
  if (m.name == "paper") return "paper's method";
  return m.name;
}

void Failures(std::ostream& os, const MethodStats& m, int runs) {
  if (m.failures.empty()) return;
  os << "  " << Title(m) << ": " << (runs - m.succeeded) << " of " << runs << " runs failed:";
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

  for (const MethodStats& m : r.methods) {
    if (m.calibrates) continue;
    os << "Table II  single shot, " << Title(m) << ", " << m.succeeded << " runs\n"
       << kHeader << Row("north, m", m.north_m) << Row("east, m", m.east_m) << "\n";
  }

  if (r.maneuver == scenes::Maneuver::kLoiter && !r.yaw_bias_trace_deg.empty()) {
    os << "Table III iteration of eq (16), paper's method, run " << r.trace_run
       << "\n  | k       |";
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

  for (const MethodStats& m : r.methods) {
    if (!m.calibrates) continue;
    os << "Table IV  relative altitude and yaw bias, " << Title(m) << ", " << m.succeeded
       << " runs\n"
       << kHeader << Row("h, m", m.h_m) << Row("δψ, deg", m.yaw_bias_deg) << "\n";
    os << "Table V   single shot, " << Title(m) << ", " << m.succeeded << " runs\n"
       << kHeader << Row("north, m", m.north_m) << Row("east, m", m.east_m) << Row("up, m", m.up_m)
       << "\n";
  }

  for (const MethodStats& m : r.methods) Failures(os, m, n);
}

}  // namespace geoloc::harness
