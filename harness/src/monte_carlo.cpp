#include "geoloc/harness/monte_carlo.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <sstream>
#include <thread>

#include "geoloc/estimator/rotation.h"
#include "geoloc/estimator/yaw_bias_wls.h"

namespace geoloc::harness {

std::string MonteCarloOptions::Check() const {
  if (runs < 1) return "--runs must be >= 1 (got " + std::to_string(runs) + ")";
  if (threads < 0) return "--threads must be >= 0 (0 = all cores)";
  return "";
}

namespace {

struct Samples {
  std::vector<double> north, east, up, h, yaw;
};

nlohmann::json StatsJson(const ErrorStats& e) {
  return {{"rms", e.rms}, {"std", e.std}, {"max", e.max}, {"mean", e.mean}, {"count", e.count}};
}

nlohmann::json MethodJson(const MethodStats& m) {
  nlohmann::json j = {{"north_m", StatsJson(m.north_m)},
                      {"east_m", StatsJson(m.east_m)},
                      {"succeeded", m.succeeded},
                      {"failed", {{"count", 0}, {"reasons", nlohmann::json::object()}}}};
  if (m.calibrates) {
    j["up_m"] = StatsJson(m.up_m);
    j["h_m"] = StatsJson(m.h_m);
    j["yaw_bias_deg"] = StatsJson(m.yaw_bias_deg);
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

const MethodStats* MonteCarloResult::Find(const std::string& name) const {
  for (const MethodStats& m : methods) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

MonteCarloResult RunMonteCarlo(const scenes::Scenario& scenario, const MonteCarloOptions& options) {
  MonteCarloResult out;
  out.scenario_name = scenario.name;
  out.maneuver = scenario.maneuver;
  out.options = options;
  const auto start = std::chrono::steady_clock::now();

  std::vector<RunResult> runs(options.runs);
  const int threads = std::max(
      1, std::min(options.runs, options.threads > 0
                                    ? options.threads
                                    : static_cast<int>(std::thread::hardware_concurrency())));
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int i = next++; i < options.runs; i = next++) {
      runs[i] = RunSynthetic(scenario, options.seed, static_cast<std::uint64_t>(i));
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();

  // Gather in run order, so the statistics do not depend on scheduling.
  std::vector<Samples> samples;
  double goi_bearings = 0.0, target_bearings = 0.0;
  bool have_trace = false;
  for (const RunResult& r : runs) {
    goi_bearings += r.goi_bearings;
    target_bearings += r.target_bearings;
    for (size_t k = 0; k < r.methods.size(); ++k) {
      const MethodResult& m = r.methods[k];
      if (k == out.methods.size()) {
        out.methods.push_back({});
        out.methods.back().name = m.name;
        out.methods.back().calibrates = m.calibrates;
        samples.emplace_back();
      }
      MethodStats& stats = out.methods[k];
      if (!m.ok) {
        ++stats.failures[m.reason];
        continue;
      }
      ++stats.succeeded;
      Samples& s = samples[k];
      s.north.push_back(m.target_error_ned_m.x());
      s.east.push_back(m.target_error_ned_m.y());
      s.up.push_back(-m.target_error_ned_m.z());
      if (m.calibrates) {
        s.h.push_back(m.h_error_m);
        s.yaw.push_back(m.yaw_bias_error_deg);
      }
    }
    const MethodResult* paper = r.Find("paper");
    if (!have_trace && paper && paper->ok) {
      have_trace = true;
      out.trace_run = r.run_index;
      for (double y : r.calibration.yaw_bias_trace_rad) {
        out.yaw_bias_trace_deg.push_back(estimator::RadToDeg(y));
      }
      out.h_trace_m = r.calibration.h_trace_m;
    }
  }
  for (size_t k = 0; k < out.methods.size(); ++k) {
    MethodStats& m = out.methods[k];
    m.north_m = Summarize(samples[k].north);
    m.east_m = Summarize(samples[k].east);
    m.up_m = Summarize(samples[k].up);
    m.h_m = Summarize(samples[k].h);
    m.yaw_bias_deg = Summarize(samples[k].yaw);
  }
  out.mean_goi_bearings = goi_bearings / options.runs;
  out.mean_target_bearings = target_bearings / options.runs;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.runs = std::move(runs);
  return out;
}

nlohmann::json ToJson(const MonteCarloResult& r, const scenes::Scenario& scenario) {
  nlohmann::json j;
  j["scenario"] = r.scenario_name;
  j["source"] = scenario.source_path;
  j["maneuver"] = r.maneuver == scenes::Maneuver::kOverflight ? "overflight" : "loiter";
  j["mode"] = "synthetic";
  j["runs"] = r.options.runs;
  j["seed"] = r.options.seed;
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
      os << ',' << m.ok << ',' << m.reason << ',' << m.target_error_ned_m.x() << ','
         << m.target_error_ned_m.y() << ',' << -m.target_error_ned_m.z();
      if (m.calibrates) os << ',' << m.h_error_m << ',' << m.yaw_bias_error_deg;
    }
    os << '\n';
  }
  return os.str();
}

}  // namespace geoloc::harness
