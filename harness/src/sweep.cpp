#include "geoloc/harness/sweep.h"

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iomanip>
#include <mutex>
#include <optional>
#include <sstream>

#include "geoloc/harness/atomic_file.h"
#include "geoloc/scenes/input_file.h"
#include "geoloc/scenes/scenario_loader.h"

namespace geoloc::harness {
namespace {

using nlohmann::json;

std::string Trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string::npos) return "";
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

std::string Crc32(const std::string& text) {
  const uLong crc =
      crc32(0L, reinterpret_cast<const Bytef*>(text.data()), static_cast<uInt>(text.size()));
  char buf[16];
  std::snprintf(buf, sizeof buf, "%08lx", static_cast<unsigned long>(crc));
  return buf;
}

// The whole of `text` as a finite number, or nothing.
std::optional<double> Number(const std::string& text) {
  const std::string t = Trim(text);
  if (t.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size() || errno == ERANGE || !std::isfinite(v)) return std::nullopt;
  return v;
}

// A swept value in the JSON: a number when the text is one, else the text.
json Typed(const std::string& text) {
  if (const std::optional<double> v = Number(text)) {
    if (*v == std::floor(*v) && std::abs(*v) < 1e15 &&
        text.find_first_of(".eE") == std::string::npos) {
      return static_cast<long long>(*v);
    }
    return *v;
  }
  if (text == "true" || text == "false") return text == "true";
  return text;
}

// Splits at commas outside brackets, braces and quotes.
std::vector<std::string> SplitTopLevel(const std::string& text, char sep) {
  std::vector<std::string> parts;
  std::string current;
  int depth = 0;
  char quote = 0;
  for (char c : text) {
    if (quote) {
      if (c == quote) quote = 0;
    } else if (c == '"' || c == '\'') {
      quote = c;
    } else if (c == '[' || c == '{') {
      ++depth;
    } else if (c == ']' || c == '}') {
      --depth;
    } else if (c == sep && depth == 0) {
      parts.push_back(current);
      current.clear();
      continue;
    }
    current += c;
  }
  parts.push_back(current);
  return parts;
}

// "%.12g", with float dust next to zero swept away.
std::string RangeValue(double v, double scale) {
  if (std::abs(v) < 1e-12 * scale) v = 0.0;
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.12g", v);
  return buf;
}

// RFC 4180 quoting when the text needs it.
std::string Csv(const std::string& text);

std::string Field(const json& j) {
  if (j.is_null()) return "";
  if (j.is_number_integer()) return std::to_string(j.get<long long>());
  if (j.is_number_float()) {
    std::ostringstream os;
    os << std::setprecision(10) << j.get<double>();
    return os.str();
  }
  if (j.is_boolean()) return j.get<bool>() ? "true" : "false";
  return Csv(j.get<std::string>());
}

std::string Csv(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string q = "\"";
  for (char c : text) {
    if (c == '"') q += '"';
    q += c;
  }
  return q + "\"";
}

json Finite(double v) { return std::isfinite(v) ? json(v) : json(); }

// Statistics of `e` with the standard error of the rms (delta method on
// the mean square: se(rms) = se(mean e^2) / (2 rms)).
json QuantityJson(const std::vector<double>& e, const std::string& unit,
                  std::optional<double> crlb_sigma) {
  const ErrorStats s = Summarize(e);
  double se = 0.0;
  if (s.count > 1 && s.rms > 0.0) {
    const double ms = s.rms * s.rms;
    double ss = 0.0;
    for (double x : e) ss += (x * x - ms) * (x * x - ms);
    se = std::sqrt(ss / (s.count - 1) / s.count) / (2.0 * s.rms);
  }
  json q = {{"unit", unit},         {"count", s.count},       {"rms", Finite(s.rms)},
            {"rms_se", Finite(se)}, {"mean", Finite(s.mean)}, {"std", Finite(s.std)},
            {"max", Finite(s.max)}};
  q["crlb_sigma"] = crlb_sigma ? Finite(*crlb_sigma) : json();
  return q;
}

json DetectionJson(const DetectionStats& d) {
  json misses = json::object();
  for (const auto& [cause, count] : d.misses) misses[cause] = count;
  const auto rate = [](int detected, int in_view) {
    return in_view > 0 ? json(static_cast<double>(detected) / in_view) : json();
  };
  return {{"frames", d.frames},
          {"goi_in_view", d.goi_in_view},
          {"goi_detected", d.goi_detected},
          {"target_in_view", d.target_in_view},
          {"target_detected", d.target_detected},
          {"detection_rate",
           rate(d.goi_detected + d.target_detected, d.goi_in_view + d.target_in_view)},
          {"goi_detection_rate", rate(d.goi_detected, d.goi_in_view)},
          {"target_detection_rate", rate(d.target_detected, d.target_in_view)},
          {"error_px",
           {{"count", d.error_px.count},
            {"rms", Finite(d.error_px.rms)},
            {"mean", Finite(d.error_px.mean)},
            {"std", Finite(d.error_px.std)},
            {"max", Finite(d.error_px.max)}}},
          {"error_max_px", Finite(d.error_max_px)},
          {"misses", misses}};
}

// Every method's figures at one point, from its runs.
json FiguresJson(const MonteCarloResult& r) {
  json figures = json::object();
  for (size_t k = 0; k < r.methods.size(); ++k) {
    const MethodStats& m = r.methods[k];
    std::vector<double> north, east, up, horizontal, h, yaw;
    for (const RunResult& run : r.runs) {
      if (k >= run.methods.size() || !run.methods[k].ok) continue;
      const MethodResult& x = run.methods[k];
      north.push_back(x.target_error_ned_m.x());
      east.push_back(x.target_error_ned_m.y());
      up.push_back(-x.target_error_ned_m.z());
      horizontal.push_back(std::hypot(x.target_error_ned_m.x(), x.target_error_ned_m.y()));
      h.push_back(x.h_error_m);
      yaw.push_back(x.yaw_bias_error_deg);
    }
    // The bounds that apply: delta psi and h for every calibrating method
    // (they calibrate on the GOI's bearings), the target for the fused one.
    std::optional<double> yaw_bound, h_bound, n_bound, e_bound, up_bound, hz_bound;
    if (r.crlb.ok && m.calibrates) {
      yaw_bound = r.crlb.yaw_bias_sigma_deg;
      h_bound = r.crlb.h_sigma_m;
    }
    if (r.crlb.ok && m.name == "joint_fused") {
      const Eigen::Vector3d& t = r.crlb.target_sigma_ned_m;
      n_bound = t.x();
      e_bound = t.y();
      up_bound = t.z();
      hz_bound = std::hypot(t.x(), t.y());
    }
    json q = json::object();
    q["north_m"] = QuantityJson(north, "m", n_bound);
    q["east_m"] = QuantityJson(east, "m", e_bound);
    q["horizontal_m"] = QuantityJson(horizontal, "m", hz_bound);
    if (m.calibrates) {
      q["up_m"] = QuantityJson(up, "m", up_bound);
      q["h_m"] = QuantityJson(h, "m", h_bound);
      q["yaw_bias_deg"] = QuantityJson(yaw, "deg", yaw_bound);
    }
    int failed = 0;
    json reasons = json::object();
    for (const auto& [reason, count] : m.failures) {
      reasons[reason] = count;
      failed += count;
    }
    figures[m.name] = {{"calibrates", m.calibrates}, {"succeeded", m.succeeded},
                       {"capped", m.capped},         {"failed", failed},
                       {"failures", reasons},        {"quantities", q}};
  }
  return figures;
}

// Each run's errors per method (StudyOptions::keep_run_errors).
json RunErrorsJson(const MonteCarloResult& r) {
  json out = json::object();
  for (size_t k = 0; k < r.methods.size(); ++k) {
    json runs = json::array(), n = json::array(), e = json::array(), up = json::array(),
         h = json::array(), yaw = json::array();
    for (const RunResult& run : r.runs) {
      runs.push_back(run.run_index);
      const bool ok = k < run.methods.size() && run.methods[k].ok;
      const MethodResult* x = ok ? &run.methods[k] : nullptr;
      n.push_back(ok ? Finite(x->target_error_ned_m.x()) : json());
      e.push_back(ok ? Finite(x->target_error_ned_m.y()) : json());
      up.push_back(ok ? Finite(-x->target_error_ned_m.z()) : json());
      h.push_back(ok ? Finite(x->h_error_m) : json());
      yaw.push_back(ok ? Finite(x->yaw_bias_error_deg) : json());
    }
    out[r.methods[k].name] = {{"run", runs}, {"north_m", n}, {"east_m", e},
                              {"up_m", up},  {"h_m", h},     {"yaw_bias_deg", yaw}};
  }
  return out;
}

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

std::string PointFile(const std::string& dir, size_t index, const char* ext) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "/point_%05zu.", index);
  return dir + buf + ext;
}

bool IsDirectory(const std::string& path, bool* exists) {
  struct stat st {};
  *exists = ::stat(path.c_str(), &st) == 0;
  return *exists && S_ISDIR(st.st_mode);
}

bool DirectoryEmpty(const std::string& dir) {
  DIR* d = ::opendir(dir.c_str());
  if (!d) return false;
  bool empty = true;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name != "." && name != "..") empty = false;
  }
  ::closedir(d);
  return empty;
}

// Claims the journal directory for `key` (see StudyOptions::journal_dir).
void ClaimJournalDir(const std::string& dir, const json& key, bool resume) {
  bool exists = false;
  const bool is_dir = IsDirectory(dir, &exists);
  const std::string study_file = dir + "/study.json";
  if (exists && !is_dir) {
    throw OutputPathError("the study journal " + dir +
                          " is not a directory; remove it or choose another --journal");
  }
  if (exists && !resume) {
    throw OutputPathError("the journal " + dir +
                          " of an interrupted study is there: pass --resume to continue that "
                          "study, or remove the directory to start again");
  }
  if (!exists) {
    if (::mkdir(dir.c_str(), 0777) != 0) {
      throw OutputPathError("cannot make the study journal " + dir + ": " + std::strerror(errno) +
                            " (does its parent directory exist?)");
    }
  }
  bool has_study = false;
  IsDirectory(study_file, &has_study);
  if (!has_study) {
    if (exists && !DirectoryEmpty(dir)) {
      throw OutputPathError(dir +
                            ": not a geoloc study journal (it has no study.json); remove it or "
                            "choose another --journal");
    }
    WriteFileAtomically(study_file, key.dump() + "\n");
    return;
  }
  json held;
  try {
    held = json::parse(scenes::ReadInputFile(study_file, 64ull << 20, "study journal"));
  } catch (const std::exception& e) {
    throw OutputPathError(study_file + ": not a readable study journal (" + e.what() +
                          "); remove " + dir + " to start again");
  }
  if (held != key) {
    throw OutputPathError(dir +
                          ": this journal belongs to another study (its scenario, --set, "
                          "--vary values, seed or mode differ); remove it or choose another "
                          "--out or --journal");
  }
}

// The finished point kept in the journal directory, if it is whole and is
// this point's with this many runs.
std::optional<json> ReadDone(const std::string& path, const json& identity, int runs,
                             bool need_run_errors) {
  bool exists = false;
  IsDirectory(path, &exists);
  if (!exists) return std::nullopt;
  std::string text;
  try {
    text = scenes::ReadInputFile(path, 1ull << 30, "study point");
  } catch (const scenes::InputError&) {
    return std::nullopt;
  }
  const auto tab = text.rfind('\t');
  if (tab == std::string::npos || text.size() < tab + 10 || text.back() != '\n')
    return std::nullopt;
  const std::string body = text.substr(0, tab);
  if (text.substr(tab + 1, 8) != Crc32(body)) return std::nullopt;
  try {
    json record = json::parse(body);
    for (const char* k : {"index", "mode", "overrides", "label"}) {
      if (record.at(k) != identity.at(k)) return std::nullopt;
    }
    if (record.at("monte_carlo").at("runs") != runs) return std::nullopt;
    if (need_run_errors && !record.contains("run_errors")) return std::nullopt;
    return record;
  } catch (const json::exception&) {
    return std::nullopt;
  }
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
    if (p.mode != "synthetic" && p.mode != "rendered") {
      throw scenes::InputError(name + ": mode must be synthetic or rendered (got '" + p.mode +
                               "')");
    }
    if (p.mode == "rendered" && !scenarios.back().has_world) {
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

std::string CsvField(const nlohmann::json& value) { return Field(value); }

std::string SweepAxis::Name() const {
  std::string name;
  for (const std::string& k : keys) name += (name.empty() ? "" : "+") + k;
  return name;
}

SweepAxis ParseVary(const std::string& text) {
  const std::string where = "--vary " + text + ": ";
  const auto eq = text.find('=');
  if (eq == std::string::npos) {
    throw scenes::InputError(where +
                             "expected KEY=V1,V2,... or KEY=START:STOP:STEP, e.g. "
                             "sensors.sigma_px=0.5,1,2 or sensors.sigma_px=0:4:0.5");
  }
  SweepAxis axis;
  for (const std::string& k : SplitTopLevel(text.substr(0, eq), '+')) {
    const std::string key = Trim(k);
    if (key.empty()) {
      throw scenes::InputError(where +
                               "empty key before '='; name a scenario key such as "
                               "sensors.sigma_px (several joined by '+')");
    }
    if (std::find(axis.keys.begin(), axis.keys.end(), key) != axis.keys.end()) {
      throw scenes::InputError(where + "the key " + key + " is named twice");
    }
    axis.keys.push_back(key);
  }
  const std::string values = Trim(text.substr(eq + 1));
  if (values.empty()) {
    throw scenes::InputError(where + "no values after '='; give V1,V2,... or START:STOP:STEP");
  }
  const std::vector<std::string> items = SplitTopLevel(values, ',');
  const std::vector<std::string> range = SplitTopLevel(values, ':');
  const bool structured = values.front() == '[' || values.front() == '{' || values.front() == '"' ||
                          values.front() == '\'';
  if (items.size() == 1 && range.size() > 1 && !structured) {
    std::optional<double> n[3];
    if (range.size() == 3) {
      for (int i = 0; i < 3; ++i) n[i] = Number(range[i]);
    }
    if (range.size() != 3 || !n[0] || !n[1] || !n[2]) {
      throw scenes::InputError(where + "a range is START:STOP:STEP, three numbers (got '" + values +
                               "')");
    }
    const double start = *n[0], stop = *n[1], step = *n[2];
    if (step == 0.0 || (stop - start) / step < -1e-9) {
      throw scenes::InputError(where + "the STEP " + Trim(range[2]) +
                               " does not lead from START to STOP; give a step with the sign "
                               "of STOP - START (and not 0)");
    }
    const double steps = std::floor((stop - start) / step + 1e-9);
    if (!(steps + 1 <= kMaxStudyPoints)) {
      throw scenes::InputError(where + "the range has " + RangeValue(steps + 1, 1) +
                               " values, over the limit of " + std::to_string(kMaxStudyPoints) +
                               " points; use a larger step");
    }
    const double scale = std::max({std::abs(start), std::abs(stop), std::abs(step)});
    for (int i = 0; i <= static_cast<int>(steps); ++i) {
      axis.values.push_back(RangeValue(start + i * step, scale));
    }
  } else {
    for (const std::string& item : items) {
      const std::string v = Trim(item);
      if (v.empty()) {
        throw scenes::InputError(where +
                                 "an empty value in the list; separate values by single "
                                 "commas");
      }
      if (std::find(axis.values.begin(), axis.values.end(), v) != axis.values.end()) {
        throw scenes::InputError(where + "the value " + v + " is listed twice");
      }
      axis.values.push_back(v);
    }
  }
  if (axis.values.size() > static_cast<size_t>(kMaxStudyPoints)) {
    throw scenes::InputError(where + std::to_string(axis.values.size()) +
                             " values, over the limit of " + std::to_string(kMaxStudyPoints));
  }
  return axis;
}

std::vector<StudyPoint> GridPoints(const std::vector<SweepAxis>& axes, const std::string& mode) {
  if (axes.empty()) throw scenes::InputError("--vary: give at least one KEY=VALUES to sweep");
  std::vector<std::string> keys;
  double count = 1;
  for (const SweepAxis& a : axes) {
    for (const std::string& k : a.keys) {
      if (std::find(keys.begin(), keys.end(), k) != keys.end()) {
        throw scenes::InputError("--vary: the key " + k +
                                 " is swept by two --vary; give each key once (link keys "
                                 "that move together with '+': K1+K2=...)");
      }
      keys.push_back(k);
    }
    count *= static_cast<double>(a.values.size());
  }
  if (count > kMaxStudyPoints) {
    throw scenes::InputError("--vary: the grid has " + RangeValue(count, 1) +
                             " points, over the limit of " + std::to_string(kMaxStudyPoints) +
                             "; sweep fewer values");
  }
  std::vector<StudyPoint> points;
  std::vector<size_t> at(axes.size(), 0);
  for (int n = 0; n < static_cast<int>(count); ++n) {
    StudyPoint p;
    p.mode = mode;
    for (size_t a = 0; a < axes.size(); ++a) {
      const std::string& v = axes[a].values[at[a]];
      p.values.push_back(v);
      for (const std::string& k : axes[a].keys) p.overrides.push_back(k + "=" + v);
    }
    points.push_back(p);
    for (size_t a = axes.size(); a-- > 0;) {  // the last axis fastest
      if (++at[a] < axes[a].values.size()) break;
      at[a] = 0;
    }
  }
  return points;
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

const std::vector<std::pair<std::string, std::string>>& StudyQuantities() {
  static const std::vector<std::pair<std::string, std::string>> q = {
      {"north_m", "m"},      {"east_m", "m"}, {"up_m", "m"},
      {"horizontal_m", "m"}, {"h_m", "m"},    {"yaw_bias_deg", "deg"}};
  return q;
}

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

  const std::string crc = Crc32(out.scenario_text);
  json point_keys = json::array();
  for (const StudyPoint& p : points) {
    point_keys.push_back({{"label", p.label}, {"overrides", p.overrides}, {"mode", p.mode}});
  }
  const std::string& dir = options.journal_dir;
  if (!dir.empty()) {
    ClaimJournalDir(dir,
                    {{"geoloc_study", 1},
                     {"command", options.command},
                     {"scenario_crc32", crc},
                     {"overrides", overrides},
                     {"points", point_keys},
                     {"seed", options.seed}},
                    options.resume);
  }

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
    json identity = {
        {"index", i}, {"label", p.label}, {"mode", p.mode}, {"overrides", p.overrides}};
    PointResult pr;
    if (!dir.empty()) {
      if (std::optional<json> done = ReadDone(PointFile(dir, i, "done"), identity, options.runs,
                                              options.keep_run_errors)) {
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
    MonteCarloOptions mc;
    mc.runs = options.runs;
    mc.seed = options.seed;  // the same run seeds at every point
    mc.threads = options.threads;
    mc.mode = p.mode;
    mc.stop = options.stop;
    mc.joint_methods = options.joint_methods;
    if (!dir.empty()) {
      mc.journal_path = PointFile(dir, i, "journal");
      mc.study = {{"command", options.command + "_point"},
                  {"scenario_crc32", crc},
                  {"point", i},
                  {"overrides", sets},
                  {"seed", options.seed},
                  {"mode", p.mode}};
      mc.resume = true;  // the directory's study.json was checked above
    }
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
    json record = identity;
    json values = json::object();
    for (size_t a = 0; a < axes.size() && a < p.values.size(); ++a) {
      for (const std::string& k : axes[a].keys) values[k] = Typed(p.values[a]);
    }
    record["values"] = values;
    record["resolved_scenario"] =
        scenes::ResolvedScenarioText(out.scenario_text, scenario_path, sets);
    record["methods"] = json::array();
    for (const MethodStats& m : r.methods) record["methods"].push_back(m.name);
    record["figures"] = FiguresJson(r);
    record["detection"] = p.mode == "rendered" ? DetectionJson(r.detection) : json();
    record["monte_carlo"] = ToJson(r, scenarios[i]);
    if (options.keep_run_errors) record["run_errors"] = RunErrorsJson(r);
    if (!dir.empty()) {
      // The finished point, whole or not at all; then its runs are not needed.
      const std::string body = record.dump(-1, ' ', false, json::error_handler_t::replace);
      WriteFileAtomically(PointFile(dir, i, "done"), body + "\t" + Crc32(body) + "\n");
      ::unlink(PointFile(dir, i, "journal").c_str());
    }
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

void RemoveStudyJournal(const std::string& dir) {
  if (dir.empty()) return;
  DIR* d = ::opendir(dir.c_str());
  if (!d) return;
  std::vector<std::string> ours;
  bool other = false;
  while (const dirent* e = ::readdir(d)) {
    const std::string name = e->d_name;
    if (name == "." || name == "..") continue;
    const bool point =
        name.rfind("point_", 0) == 0 &&
        (name.size() > 5 && (name.substr(name.size() - 5) == ".done" ||
                             (name.size() > 8 && name.substr(name.size() - 8) == ".journal")));
    if (point || name == "study.json" || name.find(".tmp.") != std::string::npos) {
      ours.push_back(name);
    } else {
      other = true;
    }
  }
  ::closedir(d);
  for (const std::string& name : ours) ::unlink((dir + "/" + name).c_str());
  if (!other) ::rmdir(dir.c_str());
}

json StudyJson(const StudyResult& r, const StudyProvenance& provenance) {
  json j;
  j["geoloc_study"] = 1;
  j["command"] = r.command;
  j["version"] = provenance.version;
  j["source_revision"] = provenance.source_revision;
  std::string resolved;
  try {
    resolved = scenes::ResolvedScenarioText(r.scenario_text, r.scenario_path, r.overrides);
  } catch (const scenes::InputError& e) {
    resolved = "";
  }
  json name = json(), maneuver = json();
  if (!r.results.empty()) {
    name = r.results.front().record["monte_carlo"]["scenario"];
    maneuver = r.results.front().record["monte_carlo"]["maneuver"];
  }
  j["scenario"] = {{"source", r.scenario_path}, {"name", name},
                   {"maneuver", maneuver},      {"crc32", Crc32(r.scenario_text)},
                   {"text", r.scenario_text},   {"overrides", r.overrides},
                   {"resolved", resolved}};
  j["runs"] = r.options.runs;
  j["seed"] = r.options.seed;
  j["common_random_numbers"] =
      "run i of every point draws its noise from (seed, i): the same draws at every point, "
      "scaled by that point's sigmas";
  json axes = json::array();
  for (const SweepAxis& a : r.axes) axes.push_back({{"keys", a.keys}, {"values", a.values}});
  j["axes"] = axes;
  json points = json::array();
  for (const PointResult& p : r.results) {
    points.push_back(p.record);
    points.back().erase("run_errors");
  }
  j["points"] = points;
  json exec_points = json::array();
  double busy = 0.0;
  for (const PointResult& p : r.results) {
    exec_points.push_back({{"index", p.record["index"]},
                           {"reused", p.reused},
                           {"seconds", p.seconds},
                           {"runs_computed", p.runs_computed},
                           {"runs_resumed", p.runs_resumed}});
    busy += p.seconds;
  }
  j["execution"] = {{"command_line", provenance.command_line},
                    {"threads", r.options.threads},
                    {"seconds", r.seconds},
                    {"runs_computed", r.runs_computed},
                    {"runs_resumed", r.runs_resumed},
                    {"points_reused", r.points_reused},
                    {"runs_per_second", busy > 0.0 ? json(r.runs_computed / busy) : json()},
                    {"points", exec_points}};
  return j;
}

std::string StudyCsv(const StudyResult& r) {
  std::ostringstream os;
  os << "point";
  std::vector<std::string> keys;
  for (const SweepAxis& a : r.axes) {
    for (const std::string& k : a.keys) keys.push_back(k);
  }
  for (const std::string& k : keys) os << ',' << Csv(k);
  os << ",mode,method,quantity,unit,succeeded,capped,failed,count,rms,rms_se,mean,std,max,"
        "crlb_sigma\n";
  for (const PointResult& pr : r.results) {
    const json& rec = pr.record;
    std::string prefix = Field(rec["index"]);
    const size_t index = rec["index"].get<size_t>();
    const StudyPoint& point = r.points.at(index);
    size_t axis = 0;
    for (const SweepAxis& a : r.axes) {
      for (size_t k = 0; k < a.keys.size(); ++k) prefix += "," + Csv(point.values.at(axis));
      ++axis;
    }
    prefix += "," + rec["mode"].get<std::string>();
    for (const json& name : rec["methods"]) {
      const json& m = rec["figures"][name.get<std::string>()];
      for (const auto& [q, unit] : StudyQuantities()) {
        if (!m["quantities"].contains(q)) continue;
        const json& f = m["quantities"][q];
        os << prefix << ',' << name.get<std::string>() << ',' << q << ',' << unit << ','
           << Field(m["succeeded"]) << ',' << Field(m["capped"]) << ',' << Field(m["failed"]) << ','
           << Field(f["count"]) << ',' << Field(f["rms"]) << ',' << Field(f["rms_se"]) << ','
           << Field(f["mean"]) << ',' << Field(f["std"]) << ',' << Field(f["max"]) << ','
           << Field(f["crlb_sigma"]) << '\n';
      }
    }
    const json& d = rec["detection"];
    if (d.is_object()) {
      const std::string det = prefix + ",detector,";
      const int goi = d["goi_in_view"].get<int>(), target = d["target_in_view"].get<int>();
      for (const auto& [rate, in_view] :
           {std::pair<const char*, int>{"detection_rate", goi + target},
            {"goi_detection_rate", goi},
            {"target_detection_rate", target}}) {
        os << det << rate << ",1,,,," << in_view << ",,," << Field(d[rate]) << ",,,\n";
      }
      const json& e = d["error_px"];
      os << det << "error_px,px,,,," << Field(e["count"]) << ',' << Field(e["rms"]) << ",,"
         << Field(e["mean"]) << ',' << Field(e["std"]) << ',' << Field(e["max"]) << ",\n";
      os << det << "error_max_px,px,,,," << Field(e["count"]) << ",,,,," << Field(d["error_max_px"])
         << ",\n";
    }
  }
  return os.str();
}

std::string StudyTable(const StudyResult& r) {
  std::ostringstream os;
  std::vector<std::string> keys;
  for (const SweepAxis& a : r.axes) keys.push_back(a.Name());
  const auto cell = [](const json& q, const char* stat) -> std::string {
    if (!q.is_object() || q[stat].is_null()) return "-";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.4g", q[stat].get<double>());
    return buf;
  };
  os << "  point";
  for (const std::string& k : keys) os << " | " << k;
  if (keys.empty()) os << " | source";
  os << " | method | ok | horizontal rms m | up rms m | yaw bias rms deg (CRLB) | h rms m (CRLB)\n";
  for (const PointResult& pr : r.results) {
    const json& rec = pr.record;
    const StudyPoint& point = r.points.at(rec["index"].get<size_t>());
    for (const json& name : rec["methods"]) {
      const json& m = rec["figures"][name.get<std::string>()];
      const json& q = m["quantities"];
      os << "  " << rec["index"].get<size_t>();
      for (const std::string& v : point.values) os << " | " << v;
      if (keys.empty()) os << " | " << point.label;
      os << " | " << name.get<std::string>() << " | " << m["succeeded"].get<int>() << " | "
         << cell(q["horizontal_m"], "rms") << " | "
         << (q.contains("up_m") ? cell(q["up_m"], "rms") : "-") << " | ";
      if (q.contains("yaw_bias_deg")) {
        os << cell(q["yaw_bias_deg"], "rms") << " (" << cell(q["yaw_bias_deg"], "crlb_sigma")
           << ") | " << cell(q["h_m"], "rms") << " (" << cell(q["h_m"], "crlb_sigma") << ")";
      } else {
        os << "- | -";
      }
      os << "\n";
    }
  }
  return os.str();
}

}  // namespace geoloc::harness
