// The study's outputs (monte_carlo.h): the JSON of the paper's tables
// (ToJson) and the per-run CSV (RunsCsv).
#include <sstream>

#include "geoloc/harness/io/csv_table.h"
#include "geoloc/harness/montecarlo/monte_carlo.h"
#include "geoloc/scenes/enum_names.h"

namespace geoloc::harness {
namespace {

nlohmann::json StatsJson(const ErrorStats& e) {
  return {{"rms", e.rms}, {"std", e.std}, {"max", e.max}, {"mean", e.mean}, {"count", e.count}};
}

nlohmann::json MethodJson(const MethodStats& m) {
  nlohmann::json j = {{"north_m", StatsJson(m.north_m)},
                      {"east_m", StatsJson(m.east_m)},
                      {"succeeded", m.succeeded},
                      {"capped", m.capped},
                      {"failed", {{"count", 0}, {"reasons", nlohmann::json::object()}}}};
  if (m.calibrates) {
    j["up_m"] = StatsJson(m.up_m);
    j["h_m"] = StatsJson(m.h_m);
    j["yaw_bias_deg"] = StatsJson(m.yaw_bias_deg);
  }
  if (m.nees.dof > 0) {
    j["nees"] = {{"mean", m.nees.mean},
                 {"dof", m.nees.dof},
                 {"runs", m.nees.runs},
                 {"non_finite", m.nees.non_finite},
                 {"band_95", {m.nees.band.lower, m.nees.band.upper}},
                 {"consistent", m.nees.consistent}};
  }
  int failed = 0;
  for (const auto& [reason, count] : m.failures) {
    j["failed"]["reasons"][reason] = count;
    failed += count;
  }
  j["failed"]["count"] = failed;
  return j;
}

}  // namespace

nlohmann::json ToJson(const MonteCarloResult& r, const scenes::Scenario& scenario) {
  nlohmann::json j;
  j["scenario"] = r.scenario_name;
  j["source"] = scenario.source_path;
  j["maneuver"] = scenes::ManeuverName(r.maneuver);
  j["mode"] = SourceModeName(r.options.mode);
  if (r.options.mode == SourceMode::kRendered) {
    j["render_region"] = scenes::RenderRegionName(r.render_region);
    const DetectionStats& d = r.detection;
    nlohmann::json misses = nlohmann::json::object();
    for (const auto& [cause, count] : d.misses) misses[cause] = count;
    j["detection"] = {{"frames", d.frames},
                      {"goi_in_view", d.goi_in_view},
                      {"goi_detected", d.goi_detected},
                      {"target_in_view", d.target_in_view},
                      {"target_detected", d.target_detected},
                      {"error_px", StatsJson(d.error_px)},
                      {"error_max_px", d.error_max_px},
                      {"misses", misses}};
  }
  j["runs"] = r.options.runs;
  j["seed"] = r.options.seed;
  {
    int failed = 0;
    nlohmann::json causes = nlohmann::json::object();
    for (const auto& [cause, count] : r.run_failures) {
      causes[cause] = count;
      failed += count;
    }
    j["runs_failed"] = {
        {"count", failed}, {"causes", causes}, {"messages", r.run_failure_messages}};
  }
  j["mean_goi_bearings"] = r.mean_goi_bearings;
  j["settings"] = {
      {"linearization", scenario.estimator.linearization == scenes::WlsLinearization::kPaperSingle
                            ? "paper_single"
                            : "iterated"},
      {"rectification",
       scenario.estimator.rectification == scenes::OverflightRectification::kMountOnly
           ? "mount_only"
           : "measured_attitude"},
      {"l1", scenario.estimator.l1},
      {"l2", scenario.estimator.l2},
      {"sigma_px", scenario.sensors.sigma_px}};
  j["mean_target_bearings"] = r.mean_target_bearings;
  j["methods"] = nlohmann::json::array();
  for (const MethodStats& m : r.methods) {
    j["methods"].push_back(m.name);
    j[m.name] = MethodJson(m);
  }
  if (r.crlb.ok) {
    j["crlb"] = {
        {"yaw_bias_sigma_deg", r.crlb.yaw_bias_sigma_deg},
        {"h_sigma_m", r.crlb.h_sigma_m},
        {"goi_sigma_ned_m",
         {r.crlb.goi_sigma_ned_m.x(), r.crlb.goi_sigma_ned_m.y(), r.crlb.goi_sigma_ned_m.z()}},
        {"target_fused_sigma_ned_m",
         {r.crlb.target_sigma_ned_m.x(), r.crlb.target_sigma_ned_m.y(),
          r.crlb.target_sigma_ned_m.z()}}};
  } else {
    j["crlb"] = {{"error", r.crlb.message}};
  }
  // The secondary targets (targets: in the scenario), each as the methods
  // above at its own shot; absent for a one-target scenario.
  for (const TargetStudyStats& t : r.targets) {
    nlohmann::json b;
    b["methods"] = nlohmann::json::array();
    for (const MethodStats& m : t.methods) {
      b["methods"].push_back(m.name);
      b[m.name] = MethodJson(m);
    }
    j["targets"][t.name] = b;
  }
  j["iteration_trace"] = {
      {"run", r.trace_run}, {"yaw_bias_deg", r.yaw_bias_trace_deg}, {"h_m", r.h_trace_m}};
  // Thread count and wall time are deliberately absent: the JSON of a
  // scenario and seed is byte-identical for any thread count.
  return j;
}

std::string RunsCsv(const MonteCarloResult& r) {
  std::ostringstream os;
  os.precision(10);
  os << "run,goi_bearings,target_bearings,fixed_point_steps";
  for (const MethodStats& m : r.methods) {
    for (const char* col : {"ok", "reason", "north_m", "east_m", "up_m"}) {
      os << ',' << m.name << '_' << col;
    }
    if (m.calibrates) os << ',' << m.name << "_h_error_m," << m.name << "_yaw_bias_error_deg";
  }
  os << '\n';
  for (const RunResult& x : r.runs) {
    os << x.run_index << ',' << x.goi_bearings << ',' << x.target_bearings << ','
       << x.calibration.iterations;
    for (const MethodResult& m : x.methods) {
      os << ',' << m.ok << ',' << csv::Field(m.reason) << ',' << m.target_error_ned_m.x() << ','
         << m.target_error_ned_m.y() << ',' << -m.target_error_ned_m.z();
      if (m.calibrates) os << ',' << m.h_error_m << ',' << m.yaw_bias_error_deg;
    }
    os << '\n';
  }
  return os.str();
}

}  // namespace geoloc::harness
