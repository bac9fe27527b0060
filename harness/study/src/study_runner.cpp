// Runs a study's points in turn, each a Monte Carlo with the same run seeds,
// keeping finished points in the journal (geoloc/harness/study/sweep.h).
#include <unistd.h>

#include <chrono>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "geoloc/harness/io/atomic_file.h"
#include "geoloc/harness/io/journal_checksum.h"
#include "geoloc/harness/study/sweep.h"
#include "geoloc/scenes/input_file.h"
#include "geoloc/scenes/scenario_loader.h"
#include "study_figures.h"
#include "study_journal.h"
#include "study_text.h"

namespace geoloc::harness {
namespace {

using nlohmann::json;
using util::Trim;

std::string PointName(const StudyPoint& p, size_t index, size_t count) {
  std::string name = p.label.empty()
                         ? "point " + std::to_string(index) + " of " + std::to_string(count)
                         : "point '" + p.label + "'";
  std::string sets;
  for (const std::string& o : p.overrides) sets += (sets.empty() ? "" : ", ") + o;
  return name + (sets.empty() ? "" : " (" + sets + ")");
}

std::string KeyOf(const std::string& override_text) {
  return Trim(override_text.substr(0, override_text.find('=')));
}

// Loads and checks every point's scenario from the file's `text`.
std::vector<scenes::Scenario> LoadPoints(const std::string& text, const std::string& scenario_path,
                                         const std::vector<std::string>& overrides,
                                         const std::vector<SweepAxis>& axes,
                                         const std::vector<StudyPoint>& points) {
  if (points.empty()) throw scenes::InputError("the study has no points");
  if (points.size() > static_cast<size_t>(kMaxStudyPoints)) {
    throw scenes::InputError("the study has " + std::to_string(points.size()) +
                             " points, over the limit of " + std::to_string(kMaxStudyPoints));
  }
  for (const std::string& o : overrides) {
    for (const SweepAxis& a : axes) {
      for (const std::string& k : a.keys) {
        if (KeyOf(o) == k) {
          throw scenes::InputError("--set " + o + " and --vary " + a.Name() + " both set " + k +
                                   "; the swept values would replace the --set: remove one");
        }
      }
    }
  }

  std::vector<scenes::Scenario> scenarios;
  scenarios.reserve(points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    const StudyPoint& p = points[i];
    std::vector<std::string> sets = overrides;
    sets.insert(sets.end(), p.overrides.begin(), p.overrides.end());
    const std::string name = (axes.empty() ? "" : "--vary ") + PointName(p, i, points.size());
    try {
      scenarios.push_back(scenes::LoadScenarioFromString(text, scenario_path, sets));
    } catch (const scenes::InputError& e) {
      throw scenes::InputError(name + ": " + e.what());
    }
    scenarios.back().source_path = scenario_path;
    if (p.mode != SourceMode::kSynthetic && p.mode != SourceMode::kRendered) {
      throw scenes::InputError(name + ": mode must be synthetic or rendered (got '" +
                               SourceModeName(p.mode) + "')");
    }
    if (p.mode == SourceMode::kRendered && !scenarios.back().has_world) {
      throw scenes::InputError(name + ": " + scenario_path +
                               ": --mode rendered needs a `world:` block with the GOI's and the "
                               "target's tags (docs/scenario-format.md); use --mode synthetic");
    }
  }

  return scenarios;
}

std::string ReadScenarioText(const std::string& path) {
  try {
    return scenes::ReadInputFile(path, scenes::kMaxScenarioBytes, "scenario file");
  } catch (const scenes::InputError& e) {
    throw scenes::ScenarioError(e.what());
  }
}

}  // namespace

std::vector<scenes::Scenario> LoadStudyPoints(const std::string& scenario_path,
                                              const std::vector<std::string>& overrides,
                                              const std::vector<SweepAxis>& axes,
                                              const std::vector<StudyPoint>& points) {
  return LoadPoints(ReadScenarioText(scenario_path), scenario_path, overrides, axes, points);
}

MonteCarloOptions StudyPointOptions(const StudyOptions& options, const StudyPoint& point) {
  MonteCarloOptions mc;
  mc.runs = options.runs;
  mc.seed = options.seed;  // the same run seeds at every point
  mc.threads = options.threads;
  mc.mode = point.mode;
  mc.joint_methods = options.joint_methods;
  return mc;
}

std::string StudyOptions::Check() const {
  if (command != "sweep" && command != "budget") {
    return "StudyOptions.command must be sweep or budget (got '" + command + "')";
  }
  // In the library's words: the CLI's own validators name its flags.
  if (runs < 1 || runs > kMaxMonteCarloRuns) {
    return "StudyOptions.runs must be in [1, " + std::to_string(kMaxMonteCarloRuns) + "] (got " +
           std::to_string(runs) + ")";
  }
  if (threads < 0 || threads > 1024) {
    return "StudyOptions.threads must be in [0, 1024] (0 = all cores; got " +
           std::to_string(threads) + ")";
  }
  return joint_methods.Check();
}

namespace {

// Claims options.journal_dir for this study (study::ClaimJournalDir), keyed
// by the command, the scenario file's CRC-32 `crc`, the overrides, the
// points and the seed.
void ClaimStudyJournal(const StudyOptions& options, const std::string& crc,
                       const std::vector<std::string>& overrides,
                       const std::vector<StudyPoint>& points) {
  json point_keys = json::array();
  for (const StudyPoint& p : points) {
    point_keys.push_back(
        {{"label", p.label}, {"overrides", p.overrides}, {"mode", SourceModeName(p.mode)}});
  }
  study::ClaimJournalDir(options.journal_dir,
                         {{"geoloc_study", 1},
                          {"command", options.command},
                          {"scenario_crc32", crc},
                          {"overrides", overrides},
                          {"points", point_keys},
                          {"seed", options.seed}},
                         options.resume);
}

// The Monte Carlo of point `i` (`p`, with the study's and its own --set
// `sets`): StudyPointOptions with the study's stop flag and distributor, and
// with a journal directory its own journal, resumed.
MonteCarloOptions PointMonteCarloOptions(const StudyOptions& options, const StudyPoint& p, size_t i,
                                         const std::string& crc,
                                         const std::vector<std::string>& sets) {
  const std::string& dir = options.journal_dir;
  MonteCarloOptions mc = StudyPointOptions(options, p);
  mc.stop = options.stop;
  mc.distributor = options.distributor;
  mc.task = static_cast<int>(i);
  if (!dir.empty()) {
    mc.journal_path = study::PointFile(dir, i, "journal");
    mc.study = {{"command", options.command + "_point"},
                {"scenario_crc32", crc},
                {"point", i},
                {"overrides", sets},
                {"seed", options.seed},
                {"mode", SourceModeName(p.mode)}};
    mc.resume = true;  // the directory's study.json was checked above
  }
  return mc;
}

// A finished point's record (its `identity` with the swept values, the
// resolved scenario text, the figures and the Monte Carlo's JSON), as the
// journal keeps it and the study's outputs read it.
json PointRecord(const json& identity, const std::vector<SweepAxis>& axes, const StudyPoint& p,
                 const MonteCarloResult& r, const scenes::Scenario& scenario,
                 const StudyOptions& options, const std::string& resolved_scenario) {
  json record = identity;
  json values = json::object();
  for (size_t a = 0; a < axes.size() && a < p.values.size(); ++a) {
    for (const std::string& k : axes[a].keys) values[k] = study::Typed(p.values[a]);
  }
  record["values"] = values;
  record["resolved_scenario"] = resolved_scenario;
  record["methods"] = json::array();
  for (const MethodStats& m : r.methods) record["methods"].push_back(m.name);
  record["figures"] = study::FiguresJson(r);
  record["detection"] =
      p.mode == SourceMode::kRendered ? study::DetectionJson(r.detection) : json();
  record["monte_carlo"] = ToJson(r, scenario);
  if (options.keep_run_errors) record["run_errors"] = study::RunErrorsJson(r);
  return record;
}

// Journals point `i` as done, whole or not at all (its record and the
// record's CRC-32 on one line); then its runs' journal is not needed.
void WriteFinishedPoint(const std::string& dir, size_t i, const json& record) {
  const std::string body = record.dump(-1, ' ', false, json::error_handler_t::replace);
  WriteFileAtomically(study::PointFile(dir, i, "done"), body + "\t" + Crc32Hex(body) + "\n");
  ::unlink(study::PointFile(dir, i, "journal").c_str());
}

}  // namespace

StudyResult RunStudy(const std::string& scenario_path, const std::vector<std::string>& overrides,
                     const std::vector<SweepAxis>& axes, const std::vector<StudyPoint>& points,
                     const StudyOptions& options) {
  if (const std::string bad = options.Check(); !bad.empty()) throw scenes::InputError(bad);
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  StudyResult out;
  out.command = options.command;
  out.scenario_path = scenario_path;
  out.overrides = overrides;
  out.axes = axes;
  out.options = options;
  out.points = points;
  out.scenario_text = ReadScenarioText(scenario_path);
  const std::vector<scenes::Scenario> scenarios =
      LoadPoints(out.scenario_text, scenario_path, overrides, axes, points);

  const std::string crc = Crc32Hex(out.scenario_text);
  const std::string& dir = options.journal_dir;
  if (!dir.empty()) ClaimStudyJournal(options, crc, overrides, points);

  StudyProgress progress;
  progress.points = static_cast<int>(points.size());
  progress.runs = static_cast<long long>(points.size()) * options.runs;
  std::mutex progress_mutex;
  auto report = [&] {
    progress.seconds = elapsed();
    if (options.on_progress) options.on_progress(progress);
  };
  auto stopped = [&] { return options.stop && options.stop->load(); };

  for (size_t i = 0; i < points.size(); ++i) {
    const StudyPoint& p = points[i];
    json identity = {{"index", i},
                     {"label", p.label},
                     {"mode", SourceModeName(p.mode)},
                     {"overrides", p.overrides}};
    PointResult pr;
    if (!dir.empty()) {
      if (std::optional<json> done = study::ReadDone(study::PointFile(dir, i, "done"), identity,
                                                     options.runs, options.keep_run_errors)) {
        pr.record = std::move(*done);
        pr.reused = true;
        ++out.points_reused;
        out.results.push_back(std::move(pr));
        const std::lock_guard<std::mutex> lock(progress_mutex);
        ++progress.points_done;
        progress.runs_done += options.runs;
        report();
        continue;
      }
    }
    if (stopped()) {
      out.interrupted = true;
      break;
    }
    const auto point_start = std::chrono::steady_clock::now();
    std::vector<std::string> sets = overrides;
    sets.insert(sets.end(), p.overrides.begin(), p.overrides.end());
    MonteCarloOptions mc = PointMonteCarloOptions(options, p, i, crc, sets);
    const long long runs_before = progress.runs_done;
    const long long computed_before = progress.runs_computed;
    int calls = 0;
    mc.on_run = [&](int done) {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      // The first call reports the runs read back from the journal (when
      // there are any); each later one a run this call computed.
      if (++calls > 1 || done == 1) ++progress.runs_computed;
      progress.runs_done = runs_before + done;
      report();
    };
    const MonteCarloResult r = RunMonteCarlo(scenarios[i], mc);
    pr.runs_computed = r.runs_computed;
    pr.runs_resumed = r.runs_resumed;
    out.runs_computed += r.runs_computed;
    out.runs_resumed += r.runs_resumed;
    out.journal_dropped += r.journal_dropped;
    {
      const std::lock_guard<std::mutex> lock(progress_mutex);
      progress.runs_computed = computed_before + r.runs_computed;
    }
    if (r.interrupted) {
      out.interrupted = true;
      break;
    }
    json record =
        PointRecord(identity, axes, p, r, scenarios[i], options,
                    scenes::OverriddenScenarioText(out.scenario_text, scenario_path, sets));
    if (!dir.empty()) WriteFinishedPoint(dir, i, record);
    pr.record = std::move(record);
    pr.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - point_start).count();
    out.results.push_back(std::move(pr));
    const std::lock_guard<std::mutex> lock(progress_mutex);
    ++progress.points_done;
    progress.runs_done = runs_before + options.runs;
    report();
  }
  out.seconds = elapsed();
  return out;
}

}  // namespace geoloc::harness
