#include "geoloc/harness/outputs/report_tables.h"

#include <cstdio>

namespace geoloc::harness {

std::string FixedText(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::vector<std::string> MethodTableHeader(const TruthKnown& known) {
  if (!known.points) {
    return {"method", "outcome", "δψ̂, deg", "ĥ, m", "target north, m", "east, m", "down, m"};
  }
  return {"method",         "outcome",       "δψ̂, deg",     "ĥ, m",
          "north error, m", "east error, m", "up error, m", "horizontal error, m"};
}

std::vector<std::vector<std::string>> MethodTableRows(const RunResult& result,
                                                      const TruthKnown& known) {
  std::vector<std::vector<std::string>> rows;
  for (const MethodResult& m : result.methods) {
    std::vector<std::string> row = {m.name};
    if (!m.ok) {
      row.push_back("failed: " + m.reason);
      rows.push_back(row);
      continue;
    }
    row.push_back(m.capped ? "ok (iteration cap)" : "ok");
    row.push_back(m.calibrates ? FixedText(m.yaw_bias_deg, 3) : "—");
    row.push_back(m.calibrates ? FixedText(m.h_m, 3) : "—");
    if (known.points) {
      const Eigen::Vector3d& e = m.target_error_ned_m;
      for (double v : {e.x(), e.y(), -e.z(), e.head<2>().norm()}) row.push_back(FixedText(v, 3));
    } else {
      for (int i = 0; i < 3; ++i) row.push_back(FixedText(m.target_in_nav(i), 3));
    }
    rows.push_back(row);
  }
  return rows;
}

std::vector<std::string> DetectionTableHeader() {
  return {"",
          "frames",
          "GOI detected / in view",
          "target detected / in view",
          "detection rate",
          "error rms, px (per axis)",
          "error max, px (2-D)",
          "misses by cause"};
}

std::vector<std::string> DetectionTableRow(const std::string& label, const DetectionStats& d) {
  const int in_view = d.goi_in_view + d.target_in_view;
  std::string misses;
  for (const auto& [cause, count] : d.misses) {
    misses += (misses.empty() ? "" : ", ") + cause + " x" + std::to_string(count);
  }
  return {label,
          std::to_string(d.frames),
          std::to_string(d.goi_detected) + " / " + std::to_string(d.goi_in_view),
          std::to_string(d.target_detected) + " / " + std::to_string(d.target_in_view),
          in_view > 0 ? FixedText(double(d.goi_detected + d.target_detected) / in_view, 3) : "—",
          d.error_px.count > 0 ? FixedText(d.error_px.rms, 3) : "—",
          d.error_px.count > 0 ? FixedText(d.error_max_px, 3) : "—",
          misses.empty() ? "none" : misses};
}

}  // namespace geoloc::harness
