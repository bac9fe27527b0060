#include "geoloc/harness/montecarlo/report.h"

#include <cstdio>
#include <string>

#include "geoloc/scenes/enum_names.h"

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
  if (m.name == "terrain") return "terrain model (raw yaw ray cast onto the terrain)";
  if (m.name == "paper") return "paper's method";
  if (m.name == "joint") return "joint ML calibration, single shot";
  if (m.name == "joint_fused") return "joint ML calibration, target fused over all frames";
  return m.name;
}

std::string CrlbRow(const std::string& label, double sigma) {
  char buf[160];
  std::snprintf(buf, sizeof buf, " %8.2f |          |          |          |\n", sigma);
  return "  | " + PadLabel(label, 14) + " |" + buf;
}

void NeesLine(std::ostream& os, const MethodStats& m) {
  if (m.nees.dof == 0) return;
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "  NEES (%d dof) mean %.2f over %d runs, 95%% band [%.2f, %.2f]: %s\n", m.nees.dof,
                m.nees.mean, m.nees.runs, m.nees.band.lower, m.nees.band.upper,
                m.nees.consistent ? "consistent" : "NOT consistent");
  os << buf;
}

void Failures(std::ostream& os, const MethodStats& m, int runs) {
  if (m.failures.empty()) return;
  os << "  " << Title(m) << ": " << (runs - m.succeeded) << " of " << runs << " runs failed:";
  for (const auto& [reason, count] : m.failures) os << " " << reason << " x" << count;
  os << "\n";
}

// Capped solves are in the tables above (their estimates are scored), so
// say how many there are: a figure over capped runs is not the optimum's.
void Capped(std::ostream& os, const MethodStats& m, int runs) {
  if (m.capped == 0) return;
  os << "  " << Title(m) << ": " << m.capped << " of " << runs
     << " runs stopped at the solver's iteration cap (in the table, not converged)\n";
}

}  // namespace

void PrintMonteCarloTables(std::ostream& os, const MonteCarloResult& r) {
  const int n = r.options.runs;
  os << "Scenario " << r.scenario_name << " (" << scenes::ManeuverName(r.maneuver) << "), " << n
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
    // joint_fused shares the joint calibration: its Table IV would repeat joint's.
    if (m.name != "joint_fused") {
      os << "Table IV  relative altitude and yaw bias, " << Title(m) << ", " << m.succeeded
         << " runs\n"
         << kHeader << Row("h, m", m.h_m) << Row("δψ, deg", m.yaw_bias_deg);
      if (r.crlb.ok) {
        os << CrlbRow("CRLB h, m", r.crlb.h_sigma_m)
           << CrlbRow("CRLB δψ, deg", r.crlb.yaw_bias_sigma_deg);
      }
      NeesLine(os, m);
      os << "\n";
    }
    os << "Table V   target, " << Title(m) << ", " << m.succeeded << " runs\n"
       << kHeader << Row("north, m", m.north_m) << Row("east, m", m.east_m) << Row("up, m", m.up_m);
    if (r.crlb.ok && m.name == "joint_fused") {
      os << CrlbRow("CRLB north, m", r.crlb.target_sigma_ned_m.x())
         << CrlbRow("CRLB east, m", r.crlb.target_sigma_ned_m.y());
    }
    if (m.name == "joint_fused") NeesLine(os, m);
    os << "\n";
  }

  // The secondary targets (targets:), each at its own shot frame.
  for (const TargetStudyStats& t : r.targets) {
    for (const MethodStats& m : t.methods) {
      os << "Table V   target \"" << t.name << "\", " << Title(m) << ", " << m.succeeded
         << " runs\n"
         << kHeader << Row("north, m", m.north_m) << Row("east, m", m.east_m);
      if (m.calibrates) os << Row("up, m", m.up_m);
      os << "\n";
    }
  }
  for (const MethodStats& m : r.methods) Failures(os, m, n);
  for (const MethodStats& m : r.methods) Capped(os, m, n);
  if (r.options.mode == SourceMode::kRendered) {
    const DetectionStats& d = r.detection;
    char buf[240];
    std::snprintf(buf, sizeof buf,
                  "Detection (rendered): GOI %d of %d in-view frames, target %d of %d; centre "
                  "error %.3f px rms per axis, %.3f px max\n",
                  d.goi_detected, d.goi_in_view, d.target_detected, d.target_in_view,
                  d.error_px.rms, d.error_max_px);
    os << buf;
    for (const auto& [cause, count] : d.misses) os << "  missed " << cause << " x" << count << "\n";
  }
}

}  // namespace geoloc::harness
