#include "geoloc/harness/montecarlo/monte_carlo.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>
#include <new>
#include <optional>
#include <sstream>
#include <thread>

#include "geoloc/estimator/cramer_rao.h"
#include "geoloc/estimator/yaw_bias_wls.h"
#include "geoloc/geometry/rotation.h"
#include "geoloc/harness/io/csv_table.h"
#include "geoloc/harness/montecarlo/monte_carlo_run.h"
#include "geoloc/harness/montecarlo/run_distributor.h"
#include "geoloc/harness/montecarlo/run_journal.h"
#include "geoloc/harness/sources/estimator_config.h"
#include "geoloc/harness/sources/synthetic_source.h"
#include "geoloc/scenes/camera_pose.h"
#include "geoloc/scenes/enum_names.h"
#include "geoloc/scenes/input_file.h"

namespace geoloc::harness {

std::string MonteCarloOptions::Check() const {
  // In the library's words: the CLI's own validators name its flags.
  if (runs < 1 || runs > kMaxMonteCarloRuns) {
    return "MonteCarloOptions.runs must be in [1, " + std::to_string(kMaxMonteCarloRuns) +
           "] (got " + std::to_string(runs) + ")";
  }
  if (threads < 0 || threads > 1024) {
    return "MonteCarloOptions.threads must be in [0, 1024] (0 = all cores; got " +
           std::to_string(threads) + ")";
  }
  if (mode != "synthetic" && mode != "rendered") {
    return "MonteCarloOptions.mode must be synthetic or rendered (got '" + mode + "')";
  }
  return joint_methods.Check();
}

namespace {

struct Samples {
  std::vector<double> north, east, up, h, yaw, nees;
  int nees_dof = 0;
};

CramerRaoFigures ComputeCrlb(const scenes::Scenario& scenario) {
  CramerRaoFigures out;
  // The truth poses and what each frame sees do not depend on the noise.
  SyntheticObservationSource source(scenario, 0, 0);
  std::vector<estimator::CrlbFrame> frames;
  std::vector<estimator::NavMeasurement> goi_poses;
  std::vector<estimator::CrlbFrame> goi_frames;
  const int shot_frame = ShotFrame(scenario, scenario.target.shot_time_s);
  for (int k = 0; k < source.frame_count(); ++k) {
    const FrameObservation f = source.Observe(k);
    estimator::CrlbFrame c;
    c.true_nav.time_s = f.time_s;
    c.true_nav.p_in_nav = f.truth.p_in_nav;
    c.true_nav.attitude = scenes::AttitudeOf(f.truth);
    // A gimbal's true mount of the frame; the bound takes its report noise
    // (TrueNoiseModelFor's sigma_pan_rad, sigma_tilt_rad) about it
    // (docs/conventions.md, "Gimbal: pan and tilt").
    if (f.gimbal_truth) c.R_body_from_camera = scenes::BodyFromGimbal(*f.gimbal_truth);
    if (f.goi.in_view) {
      c.points_seen.push_back(0);
      goi_poses.push_back(c.true_nav);
      goi_frames.push_back(c);
    }
    // A moving target has one position per frame: the bound is then that of
    // the single shot, the target seen in the shot frame alone (at its
    // position there) with the calibration from every GOI frame.
    const bool moving = scenario.target.moves();
    if (f.target.in_view && (!moving || f.frame_index == shot_frame)) c.points_seen.push_back(1);
    if (!c.points_seen.empty()) frames.push_back(c);
  }
  std::vector<estimator::CrlbPoint> points(2);
  points[0].p_in_nav = scenario.goi.p_in_nav;
  points[1].p_in_nav = scenario.target.PositionAt(scenes::FrameTime(scenario, shot_frame));
  points[1].down_tied_to_goi = true;
  const bool gimbal = scenario.camera.mount == scenes::CameraMountKind::kGimbal;
  // A gimbal's frames carry their mounts; the fixed argument is then unused.
  const Eigen::Matrix3d R_body_from_camera =
      gimbal ? Eigen::Matrix3d::Identity() : scenes::BodyFromCamera(scenario.camera);
  const estimator::MeasurementNoise noise = TrueNoiseModelFor(scenario);
  // Calibration (Table IV): the GOI's bearings alone, as every calibrating
  // method uses them.
  const estimator::CramerRaoBound goi =
      gimbal ? estimator::ComputeGoiCramerRaoBound(goi_frames, scenario.goi.p_in_nav,
                                                   R_body_from_camera, noise)
             : estimator::ComputeGoiCramerRaoBound(goi_poses, scenario.goi.p_in_nav,
                                                   R_body_from_camera, noise);
  // Target: every frame that sees the GOI or the target, the target on the
  // GOI's plane.
  const estimator::CramerRaoBound all =
      estimator::ComputeCramerRaoBound(frames, points, R_body_from_camera, noise);
  for (const estimator::CramerRaoBound* b : {&goi, &all}) {
    if (b->status != estimator::Status::kOk) {
      out.message = b->message;
      return out;
    }
  }
  out.ok = true;
  out.yaw_bias_sigma_deg = geometry::RadToDeg(goi.yaw_bias_sigma_rad);
  out.h_sigma_m = goi.h_sigma_m;
  out.goi_sigma_ned_m = goi.point_covariance_ned[0].diagonal().cwiseSqrt();
  out.target_sigma_ned_m = all.point_covariance_ned[1].diagonal().cwiseSqrt();
  return out;
}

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

// Every run's method results (one list per run, in run order) as the
// statistics of each method, in the runs' method order.
std::vector<MethodStats> AggregateMethods(
    const std::vector<const std::vector<MethodResult>*>& runs) {
  std::vector<MethodStats> out;
  std::vector<Samples> samples;
  for (const std::vector<MethodResult>* methods : runs) {
    for (size_t k = 0; k < methods->size(); ++k) {
      const MethodResult& m = (*methods)[k];
      if (k == out.size()) {
        out.push_back({});
        out.back().name = m.name;
        out.back().calibrates = m.calibrates;
        samples.emplace_back();
      }
      MethodStats& stats = out[k];
      if (!m.ok) {
        ++stats.failures[m.reason];
        continue;
      }
      ++stats.succeeded;
      stats.capped += m.capped;
      Samples& s = samples[k];
      s.north.push_back(m.target_error_ned_m.x());
      s.east.push_back(m.target_error_ned_m.y());
      s.up.push_back(-m.target_error_ned_m.z());
      if (m.calibrates) {
        s.h.push_back(m.h_error_m);
        s.yaw.push_back(m.yaw_bias_error_deg);
      }
      if (m.nees_dof > 0) {
        s.nees.push_back(m.nees);
        s.nees_dof = m.nees_dof;
      }
    }
  }
  for (size_t k = 0; k < out.size(); ++k) {
    MethodStats& m = out[k];
    m.north_m = Summarize(samples[k].north);
    m.east_m = Summarize(samples[k].east);
    m.up_m = Summarize(samples[k].up);
    m.h_m = Summarize(samples[k].h);
    m.yaw_bias_deg = Summarize(samples[k].yaw);
    if (samples[k].nees_dof > 0) {
      m.nees = estimator::SummarizeNees(samples[k].nees, samples[k].nees_dof);
    }
  }
  return out;
}

}  // namespace

const MethodStats* MonteCarloResult::Find(const std::string& name) const {
  for (const MethodStats& m : methods) {
    if (m.name == name) return &m;
  }
  return nullptr;
}

scenes::RenderRegion RenderedStudyRegion(const scenes::Scenario& scenario) {
  if (scenario.render.region != scenes::RenderRegion::kDefault) return scenario.render.region;
  return scenario.renderer == scenes::RendererBackend::kOsmesa ? scenes::RenderRegion::kFull
                                                               : scenes::RenderRegion::kTags;
}

MonteCarloResult RunMonteCarlo(const scenes::Scenario& scenario, const MonteCarloOptions& options) {
  if (const std::string bad = options.Check(); !bad.empty()) throw scenes::InputError(bad);
  MonteCarloResult out;
  out.scenario_name = scenario.name;
  out.maneuver = scenario.maneuver;
  out.options = options;
  const auto start = std::chrono::steady_clock::now();

  std::vector<std::optional<RunRecord>> records(options.runs);
  const bool rendered = options.mode == "rendered";
  std::optional<RunJournal> journal;
  if (!options.journal_path.empty()) {
    // A rendered study's runs depend on the region it traced (the default
    // changed from full to tags): a journal of the other region is another
    // study's, not one to resume.
    nlohmann::json study = options.study;
    if (rendered && study.is_object()) {
      study["render_region"] = scenes::RenderRegionName(RenderedStudyRegion(scenario));
    }
    journal.emplace(options.journal_path, study, options.resume);
    out.journal_dropped = journal->dropped_records();
    for (const auto& [index, record] : journal->loaded()) {
      if (index < records.size()) {
        records[index] = record;
        ++out.runs_resumed;
      }
    }
  }
  const MonteCarloRun compute(scenario, options);
  if (rendered) out.render_region = RenderedStudyRegion(scenario);
  std::atomic<int> finished{out.runs_resumed};
  std::atomic<int> computed{0};
  if (options.on_run && out.runs_resumed > 0) options.on_run(out.runs_resumed);
  std::atomic<bool> halted{false};  // another process failed: claim no more
  auto stopped = [&] { return (options.stop && options.stop->load()) || halted.load(); };
  std::atomic<int> next{0};
  // The next run to compute, skipping those from the journal; -1 when none
  // is left or the study is stopping. The local threads and the distributor
  // (the other processes) take runs from here alike.
  auto claim = [&]() -> int {
    for (int i = next++; i < options.runs; i = next++) {
      if (stopped()) return -1;
      if (!records[i]) return i;
    }
    return -1;
  };
  std::mutex journal_error_mutex;
  std::exception_ptr journal_error;
  // A finished run, from this process or another: journaled as it arrives
  // (a kill loses only the runs in flight), kept by its index.
  auto finish = [&](RunRecord r) {
    try {
      if (journal) journal->Append(r);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(journal_error_mutex);
      if (!journal_error) journal_error = std::current_exception();
    }
    const size_t i = r.run_index;
    records[i] = std::move(r);
    ++computed;
    const int done = ++finished;
    if (options.on_run) options.on_run(done);
  };
  auto worker = [&] {
    for (int i = claim(); i >= 0; i = claim()) finish(compute(i));
  };
  // The other processes, served from a thread of their own while this
  // process's threads compute.
  std::exception_ptr remote_error;
  std::thread serving;
  if (options.distributor) {
    RunQueue queue;
    queue.claim = claim;
    queue.exhausted = [&] { return stopped() || next.load() >= options.runs; };
    queue.deliver = [&](RunRecord r) {
      if (r.run_index >= records.size() || records[r.run_index]) {
        throw DistributedError("a process returned run " + std::to_string(r.run_index) +
                               ", which was not handed out");
      }
      finish(std::move(r));
    };
    queue.halt = [&] { halted = true; };
    serving = std::thread([&, queue] {
      try {
        options.distributor->Serve(options.task, queue);
      } catch (...) {
        remote_error = std::current_exception();
        halted = true;
      }
    });
  }
  // Rendered runs go one after another (the renderer's threads work inside
  // a frame); synthetic runs in parallel.
  const int threads =
      rendered ? 1
               : std::max(1, std::min(options.runs,
                                      options.threads > 0
                                          ? options.threads
                                          : static_cast<int>(std::thread::hardware_concurrency())));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (serving.joinable()) serving.join();
  if (journal_error) std::rethrow_exception(journal_error);
  if (remote_error) {  // every run that came back is journaled: sync it, then report
    if (journal) journal->Sync();
    std::rethrow_exception(remote_error);
  }
  if (journal) journal->Sync();
  out.runs_computed = computed;
  out.runs_finished = finished;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (out.runs_finished < options.runs) {
    out.interrupted = true;
    return out;
  }

  std::vector<RunResult> runs;
  runs.reserve(options.runs);
  for (std::optional<RunRecord>& r : records) {
    if (r->failed) {
      ++out.run_failures[r->failure_cause];
      if (out.run_failure_messages.size() < 10) {
        out.run_failure_messages.push_back("run " + std::to_string(r->run_index) + " (seed " +
                                           std::to_string(options.seed) +
                                           "): " + r->failure_message);
      }
      continue;
    }
    if (rendered) Accumulate(out.detection, r->detection);
    runs.push_back(std::move(r->result));
  }

  // Gather in run order, so the statistics do not depend on scheduling.
  double goi_bearings = 0.0, target_bearings = 0.0;
  bool have_trace = false;
  std::vector<const std::vector<MethodResult>*> primary;
  for (const RunResult& r : runs) {
    goi_bearings += r.goi_bearings;
    target_bearings += r.target_bearings;
    primary.push_back(&r.methods);
    const MethodResult* paper = r.Find("paper");
    if (!have_trace && paper && paper->ok) {
      have_trace = true;
      out.trace_run = r.run_index;
      for (double y : r.calibration.yaw_bias_trace_rad) {
        out.yaw_bias_trace_deg.push_back(geometry::RadToDeg(y));
      }
      out.h_trace_m = r.calibration.h_trace_m;
    }
  }
  out.methods = AggregateMethods(primary);
  // Each secondary target's shot, over the runs, as the primary's.
  for (const scenes::TargetSpec& t : scenario.other_targets) {
    if (t.role != scenes::TargetRole::kSecondary) continue;
    std::vector<const std::vector<MethodResult>*> shots;
    for (const RunResult& r : runs) {
      for (const TargetResult& x : r.targets) {
        if (x.name == t.name) shots.push_back(&x.shot);
      }
    }
    out.targets.push_back({t.name, AggregateMethods(shots)});
  }
  try {
    out.crlb = ComputeCrlb(scenario);
  } catch (const std::exception& e) {  // a scenario built in code may not set up
    out.crlb.ok = false;
    out.crlb.message = e.what();
  }
  const double with_result = std::max<size_t>(1, runs.size());
  out.mean_goi_bearings = goi_bearings / with_result;
  out.mean_target_bearings = target_bearings / with_result;
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.runs = std::move(runs);
  return out;
}

nlohmann::json ToJson(const MonteCarloResult& r, const scenes::Scenario& scenario) {
  nlohmann::json j;
  j["scenario"] = r.scenario_name;
  j["source"] = scenario.source_path;
  j["maneuver"] = scenes::ManeuverName(r.maneuver);
  j["mode"] = r.options.mode;
  if (r.options.mode == "rendered") {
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
