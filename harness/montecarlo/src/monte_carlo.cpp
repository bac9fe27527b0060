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
#include "geoloc/harness/montecarlo/monte_carlo_run.h"
#include "geoloc/harness/montecarlo/run_distributor.h"
#include "geoloc/harness/montecarlo/run_journal.h"
#include "geoloc/harness/sources/estimator_config.h"
#include "geoloc/harness/sources/synthetic_source.h"
#include "geoloc/scenes/camera_pose.h"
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
  if (mode != SourceMode::kSynthetic && mode != SourceMode::kRendered) {
    return std::string("MonteCarloOptions.mode must be synthetic or rendered (got '") +
           SourceModeName(mode) + "')";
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

namespace {

// Opens options.journal_path (when set) as `journal` (a RunJournal is not
// movable) and puts the runs it holds into `records`, counting them in
// out.runs_resumed and the records it dropped in out.journal_dropped.
// `journal` stays empty when the path is.
void OpenJournal(const scenes::Scenario& scenario, const MonteCarloOptions& options,
                 std::vector<std::optional<RunRecord>>& records, MonteCarloResult& out,
                 std::optional<RunJournal>& journal) {
  if (options.journal_path.empty()) return;
  // A rendered study's runs depend on the region it traced (the default
  // changed from full to tags): a journal of the other region is another
  // study's, not one to resume.
  nlohmann::json study = options.study;
  if (options.mode == SourceMode::kRendered && study.is_object()) {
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

// The runs of one study as they are handed out and come back, shared by this
// process's threads and the distributor's (every member is thread-safe).
// `records` holds every finished run by its index; those already there (from
// the journal) are never handed out.
class RunSchedule {
 public:
  RunSchedule(const MonteCarloOptions& options, std::vector<std::optional<RunRecord>>& records,
              RunJournal* journal, int resumed)
      : options_(options), records_(records), journal_(journal), finished_(resumed) {}

  // True once options.stop is set or another process failed.
  bool Stopped() const { return (options_.stop && options_.stop->load()) || halted_.load(); }
  // Another process failed: claim no more.
  void Halt() { halted_ = true; }
  // True when Claim would hand out nothing more.
  bool Exhausted() const { return Stopped() || next_.load() >= options_.runs; }

  // The next run to compute, skipping those from the journal; -1 when none
  // is left or the study is stopping.
  int Claim() {
    for (int i = next_++; i < options_.runs; i = next_++) {
      if (Stopped()) return -1;
      if (!records_[i]) return i;
    }
    return -1;
  }

  // A finished run, from this process or another: journaled as it arrives
  // (a kill loses only the runs in flight), kept by its index, reported to
  // options.on_run. A journal write's error is kept for RethrowJournalError.
  void Finish(RunRecord r) {
    try {
      if (journal_) journal_->Append(r);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(journal_error_mutex_);
      if (!journal_error_) journal_error_ = std::current_exception();
    }
    const size_t i = r.run_index;
    records_[i] = std::move(r);
    ++computed_;
    const int done = ++finished_;
    if (options_.on_run) options_.on_run(done);
  }

  // A run from another process: Finish, after checking that it was handed
  // out (throws DistributedError otherwise).
  void Deliver(RunRecord r) {
    if (r.run_index >= records_.size() || records_[r.run_index]) {
      throw DistributedError("a process returned run " + std::to_string(r.run_index) +
                             ", which was not handed out");
    }
    Finish(std::move(r));
  }

  // Call once every thread has joined.
  void RethrowJournalError() const {
    if (journal_error_) std::rethrow_exception(journal_error_);
  }
  int computed() const { return computed_; }
  int finished() const { return finished_; }

 private:
  const MonteCarloOptions& options_;
  std::vector<std::optional<RunRecord>>& records_;
  RunJournal* journal_;
  std::atomic<int> next_{0};
  std::atomic<int> computed_{0};
  std::atomic<int> finished_;
  std::atomic<bool> halted_{false};
  std::mutex journal_error_mutex_;
  std::exception_ptr journal_error_;
};

// Serves the other processes (options.distributor) from a thread of its own
// while this process's threads compute; what Serve throws goes to
// `remote_error` and halts the schedule. No thread without a distributor.
std::thread ServeOtherProcesses(const MonteCarloOptions& options, RunSchedule& schedule,
                                std::exception_ptr& remote_error) {
  if (!options.distributor) return {};
  RunQueue queue;
  queue.claim = [&schedule] { return schedule.Claim(); };
  queue.exhausted = [&schedule] { return schedule.Exhausted(); };
  queue.deliver = [&schedule](RunRecord r) { schedule.Deliver(std::move(r)); };
  queue.halt = [&schedule] { schedule.Halt(); };
  return std::thread([&options, &schedule, &remote_error, queue] {
    try {
      options.distributor->Serve(options.task, queue);
    } catch (...) {
      remote_error = std::current_exception();
      schedule.Halt();
    }
  });
}

// Computes every run of `schedule` not yet finished, on this process's
// threads and the other processes, then syncs the journal. Rethrows a
// journal write's error, or (after the sync) another process's.
void ComputeRuns(const MonteCarloOptions& options, const MonteCarloRun& compute,
                 RunSchedule& schedule, RunJournal* journal) {
  auto worker = [&] {
    for (int i = schedule.Claim(); i >= 0; i = schedule.Claim()) schedule.Finish(compute(i));
  };
  std::exception_ptr remote_error;
  std::thread serving = ServeOtherProcesses(options, schedule, remote_error);
  // Rendered runs go one after another (the renderer's threads work inside
  // a frame); synthetic runs in parallel.
  const int threads =
      compute.rendered()
          ? 1
          : std::max(1, std::min(options.runs,
                                 options.threads > 0
                                     ? options.threads
                                     : static_cast<int>(std::thread::hardware_concurrency())));
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (serving.joinable()) serving.join();
  schedule.RethrowJournalError();
  if (remote_error) {  // every run that came back is journaled: sync it, then report
    if (journal) journal->Sync();
    std::rethrow_exception(remote_error);
  }
  if (journal) journal->Sync();
}

// The results of the runs that did not fail, in run order; the failed ones
// are counted by cause in out.run_failures (the first ten messages kept),
// and a rendered study's detection counts accumulated into out.detection.
std::vector<RunResult> TakeRunResults(std::vector<std::optional<RunRecord>>& records,
                                      const MonteCarloOptions& options, bool rendered,
                                      MonteCarloResult& out) {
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
  return runs;
}

// The study's figures from its runs, gathered in run order so that they do
// not depend on scheduling: every method's statistics (the primary target's
// and each secondary's shot), the mean bearing counts, the first paper run's
// iteration trace and the Cramér–Rao bound.
void AggregateRuns(const scenes::Scenario& scenario, const std::vector<RunResult>& runs,
                   MonteCarloResult& out) {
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
}

}  // namespace

MonteCarloResult RunMonteCarlo(const scenes::Scenario& scenario, const MonteCarloOptions& options) {
  if (const std::string bad = options.Check(); !bad.empty()) throw scenes::InputError(bad);
  MonteCarloResult out;
  out.scenario_name = scenario.name;
  out.maneuver = scenario.maneuver;
  out.options = options;
  const auto start = std::chrono::steady_clock::now();

  std::vector<std::optional<RunRecord>> records(options.runs);
  const bool rendered = options.mode == SourceMode::kRendered;
  std::optional<RunJournal> journal;
  OpenJournal(scenario, options, records, out, journal);
  const MonteCarloRun compute(scenario, options);
  if (rendered) out.render_region = RenderedStudyRegion(scenario);
  RunSchedule schedule(options, records, journal ? &*journal : nullptr, out.runs_resumed);
  if (options.on_run && out.runs_resumed > 0) options.on_run(out.runs_resumed);
  ComputeRuns(options, compute, schedule, journal ? &*journal : nullptr);
  out.runs_computed = schedule.computed();
  out.runs_finished = schedule.finished();
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (out.runs_finished < options.runs) {
    out.interrupted = true;
    return out;
  }
  std::vector<RunResult> runs = TakeRunResults(records, options, rendered, out);
  AggregateRuns(scenario, runs, out);
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out.runs = std::move(runs);
  return out;
}

}  // namespace geoloc::harness
