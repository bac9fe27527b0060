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

void Finish(const Samples& s, MethodStats& m) {
  m.north_m = Summarize(s.north);
  m.east_m = Summarize(s.east);
  m.up_m = Summarize(s.up);
  m.h_m = Summarize(s.h);
  m.yaw_bias_deg = Summarize(s.yaw);
}

nlohmann::json StatsJson(const ErrorStats& e) {
  return {{"rms", e.rms}, {"std", e.std}, {"max", e.max}, {"mean", e.mean}, {"count", e.count}};
}

nlohmann::json MethodJson(const MethodStats& m, bool with_calibration) {
  nlohmann::json j = {{"north_m", StatsJson(m.north_m)},
                      {"east_m", StatsJson(m.east_m)},
                      {"succeeded", m.succeeded},
                      {"failed", {{"count", 0}, {"reasons", nlohmann::json::object()}}}};
  if (with_calibration) {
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

MonteCarloResult RunMonteCarlo(const scenes::Scenario& scenario, const MonteCarloOptions& options) {
  MonteCarloResult out;
  out.scenario_name = scenario.name;
  out.maneuver = scenario.maneuver;
  out.options = options;
  const auto start = std::chrono::steady_clock::now();

  std::vector<SyntheticRunResult> runs(options.runs);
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
  Samples usual, paper;
  double bearings = 0.0;
  bool have_trace = false;
  for (const SyntheticRunResult& r : runs) {
    bearings += r.goi_bearings;
    if (r.usual.ok) {
      ++out.usual.succeeded;
      usual.north.push_back(r.usual_error_ned_m.x());
      usual.east.push_back(r.usual_error_ned_m.y());
    } else {
      ++out.usual.failures[r.usual.reason];
    }
    if (r.paper.ok) {
      ++out.paper.succeeded;
      paper.north.push_back(r.paper_error_ned_m.x());
      paper.east.push_back(r.paper_error_ned_m.y());
      paper.up.push_back(-r.paper_error_ned_m.z());
      paper.h.push_back(r.h_error_m);
      paper.yaw.push_back(r.yaw_bias_error_deg);
      if (!have_trace) {
        have_trace = true;
        out.trace_run = r.run_index;
        for (double y : r.calibration.yaw_bias_trace_rad) {
          out.yaw_bias_trace_deg.push_back(estimator::RadToDeg(y));
        }
        out.h_trace_m = r.calibration.h_trace_m;
      }
    } else {
      ++out.paper.failures[r.paper.reason];
    }
  }
  Finish(usual, out.usual);
  Finish(paper, out.paper);
  out.mean_goi_bearings = bearings / options.runs;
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
  j["usual"] = MethodJson(r.usual, false);
  j["paper"] = MethodJson(r.paper, true);
  j["iteration_trace"] = {
      {"run", r.trace_run}, {"yaw_bias_deg", r.yaw_bias_trace_deg}, {"h_m", r.h_trace_m}};
  // Thread count and wall time are deliberately absent: the JSON of a
  // scenario and seed is byte-identical for any thread count.
  return j;
}

std::string RunsCsv(const MonteCarloResult& r) {
  std::ostringstream os;
  os.precision(10);
  os << "run,goi_bearings,usual_ok,usual_reason,usual_north_m,usual_east_m,paper_ok,paper_reason,"
        "paper_north_m,paper_east_m,paper_up_m,h_error_m,yaw_bias_error_deg,fixed_point_steps\n";
  for (const SyntheticRunResult& x : r.runs) {
    os << x.run_index << ',' << x.goi_bearings << ',' << x.usual.ok << ',' << x.usual.reason << ','
       << x.usual_error_ned_m.x() << ',' << x.usual_error_ned_m.y() << ',' << x.paper.ok << ','
       << x.paper.reason << ',' << x.paper_error_ned_m.x() << ',' << x.paper_error_ned_m.y() << ','
       << -x.paper_error_ned_m.z() << ',' << x.h_error_m << ',' << x.yaw_bias_error_deg << ','
       << x.calibration.iterations << '\n';
  }
  return os.str();
}

}  // namespace geoloc::harness
