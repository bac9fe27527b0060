#include "geoloc/harness/montecarlo/run_journal.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <stdexcept>

#include "geoloc/harness/io/atomic_file.h"
#include "geoloc/harness/io/journal_checksum.h"
#include "geoloc/scenes/input_file.h"

namespace geoloc::harness {
namespace {

using nlohmann::json;

// A journal holds at most this many bytes: far more than a million runs.
constexpr std::uint64_t kMaxJournalBytes = 1ull << 30;

// Finite doubles as JSON numbers (nlohmann writes the shortest text that
// reads back to the same bits); the others, which JSON lacks, as strings.
json D(double v) {
  if (std::isfinite(v)) return v;
  if (std::isnan(v)) return "nan";
  return v > 0 ? "inf" : "-inf";
}

double FromD(const json& j) {
  if (j.is_number()) return j.get<double>();
  const std::string s = j.get<std::string>();
  if (s == "nan") return std::nan("");
  if (s == "inf") return HUGE_VAL;
  if (s == "-inf") return -HUGE_VAL;
  throw std::runtime_error("bad number '" + s + "'");
}

json Vec(const Eigen::Vector3d& v) { return {D(v.x()), D(v.y()), D(v.z())}; }
Eigen::Vector3d FromVec(const json& j) {
  return Eigen::Vector3d(FromD(j.at(0)), FromD(j.at(1)), FromD(j.at(2)));
}

json Doubles(const std::vector<double>& v) {
  json a = json::array();
  for (double x : v) a.push_back(D(x));
  return a;
}
std::vector<double> FromDoubles(const json& j) {
  std::vector<double> v;
  for (const json& x : j) v.push_back(FromD(x));
  return v;
}

json Stats(const ErrorStats& e) {
  return {{"count", e.count},
          {"rms", D(e.rms)},
          {"mean", D(e.mean)},
          {"std", D(e.std)},
          {"max", D(e.max)}};
}
ErrorStats FromStats(const json& j) {
  ErrorStats e;
  e.count = j.at("count").get<int>();
  e.rms = FromD(j.at("rms"));
  e.mean = FromD(j.at("mean"));
  e.std = FromD(j.at("std"));
  e.max = FromD(j.at("max"));
  return e;
}

json Method(const MethodResult& m) {
  return {{"name", m.name},
          {"calibrates", m.calibrates},
          {"ok", m.ok},
          {"reason", m.reason},
          {"message", m.message},
          {"capped", m.capped},
          {"target_in_nav", Vec(m.target_in_nav)},
          {"target_error_ned_m", Vec(m.target_error_ned_m)},
          {"h_m", D(m.h_m)},
          {"yaw_bias_deg", D(m.yaw_bias_deg)},
          {"nees", D(m.nees)},
          {"nees_dof", m.nees_dof},
          {"h_error_m", D(m.h_error_m)},
          {"yaw_bias_error_deg", D(m.yaw_bias_error_deg)}};
}
MethodResult FromMethod(const json& j) {
  MethodResult m;
  m.name = j.at("name").get<std::string>();
  m.calibrates = j.at("calibrates").get<bool>();
  m.ok = j.at("ok").get<bool>();
  m.reason = j.at("reason").get<std::string>();
  m.message = j.at("message").get<std::string>();
  // Absent from a journal written before the key existed: no solve was
  // counted as capped then.
  m.capped = j.value("capped", false);
  m.target_in_nav = FromVec(j.at("target_in_nav"));
  m.target_error_ned_m = FromVec(j.at("target_error_ned_m"));
  m.h_m = FromD(j.at("h_m"));
  m.yaw_bias_deg = FromD(j.at("yaw_bias_deg"));
  m.nees = FromD(j.at("nees"));
  m.nees_dof = j.at("nees_dof").get<int>();
  m.h_error_m = FromD(j.at("h_error_m"));
  m.yaw_bias_error_deg = FromD(j.at("yaw_bias_error_deg"));
  return m;
}

json Detection(const DetectionStats& d) {
  json misses = json::object();
  for (const auto& [cause, count] : d.misses) misses[cause] = count;
  return {{"frames", d.frames},
          {"goi_in_view", d.goi_in_view},
          {"goi_detected", d.goi_detected},
          {"target_in_view", d.target_in_view},
          {"target_detected", d.target_detected},
          {"error_px", Stats(d.error_px)},
          {"error_max_px", D(d.error_max_px)},
          {"misses", misses}};
}
DetectionStats FromDetection(const json& j) {
  DetectionStats d;
  d.frames = j.at("frames").get<int>();
  d.goi_in_view = j.at("goi_in_view").get<int>();
  d.goi_detected = j.at("goi_detected").get<int>();
  d.target_in_view = j.at("target_in_view").get<int>();
  d.target_detected = j.at("target_detected").get<int>();
  d.error_px = FromStats(j.at("error_px"));
  d.error_max_px = FromD(j.at("error_max_px"));
  for (const auto& [cause, count] : j.at("misses").items()) d.misses[cause] = count.get<int>();
  return d;
}

// The JSON of one journal line, or nothing when the line fails its check.
std::optional<json> CheckedLine(const std::string& line) {
  const auto tab = line.rfind('\t');
  if (tab == std::string::npos) return std::nullopt;
  const std::string text = line.substr(0, tab);
  if (line.substr(tab + 1) != Crc32Hex(text)) return std::nullopt;
  try {
    return json::parse(text);
  } catch (const json::exception&) {
    return std::nullopt;
  }
}

double NowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

json ToJson(const RunRecord& r) {
  json j = {{"run", r.run_index}};
  if (r.failed) {
    j["failed"] = {{"cause", r.failure_cause}, {"message", r.failure_message}};
    return j;
  }
  const RunResult& x = r.result;
  json methods = json::array();
  for (const MethodResult& m : x.methods) methods.push_back(Method(m));
  j["goi_bearings"] = x.goi_bearings;
  j["target_bearings"] = x.target_bearings;
  j["methods"] = methods;
  j["calibration"] = {{"iterations", x.calibration.iterations},
                      {"yaw_bias_trace_rad", Doubles(x.calibration.yaw_bias_trace_rad)},
                      {"h_trace_m", Doubles(x.calibration.h_trace_m)}};
  j["detection"] = Detection(r.detection);
  // The secondary targets' shots (a scenario with targets: only, so a
  // one-target study's records are as before).
  json targets = json::array();
  for (const TargetResult& t : x.targets) {
    if (t.role != scenes::TargetRole::kSecondary) continue;
    json shot = json::array();
    for (const MethodResult& m : t.shot) shot.push_back(Method(m));
    targets.push_back({{"name", t.name}, {"methods", shot}});
  }
  if (!targets.empty()) j["targets"] = targets;
  return j;
}

RunRecord RunRecordFromJson(const json& j) {
  RunRecord r;
  try {
    r.run_index = j.at("run").get<std::uint64_t>();
    if (j.contains("failed")) {
      r.failed = true;
      r.failure_cause = j["failed"].at("cause").get<std::string>();
      r.failure_message = j["failed"].at("message").get<std::string>();
      return r;
    }
    RunResult& x = r.result;
    x.run_index = r.run_index;
    x.goi_bearings = j.at("goi_bearings").get<int>();
    x.target_bearings = j.at("target_bearings").get<int>();
    for (const json& m : j.at("methods")) x.methods.push_back(FromMethod(m));
    const json& c = j.at("calibration");
    x.calibration.iterations = c.at("iterations").get<int>();
    x.calibration.yaw_bias_trace_rad = FromDoubles(c.at("yaw_bias_trace_rad"));
    x.calibration.h_trace_m = FromDoubles(c.at("h_trace_m"));
    r.detection = FromDetection(j.at("detection"));
    if (j.contains("targets")) {
      for (const json& t : j.at("targets")) {
        TargetResult target;
        target.name = t.at("name").get<std::string>();
        target.role = scenes::TargetRole::kSecondary;
        for (const json& m : t.at("methods")) target.shot.push_back(FromMethod(m));
        x.targets.push_back(std::move(target));
      }
    }
  } catch (const json::exception& e) {
    throw std::runtime_error(std::string("malformed run record: ") + e.what());
  }
  return r;
}

RunJournal::RunJournal(std::string path, json study, bool resume) : path_(std::move(path)) {
  const json header = {{"geoloc_journal", 1}, {"study", study}};
  struct stat st {};
  const bool exists = ::stat(path_.c_str(), &st) == 0;
  if (exists && !resume) {
    throw OutputPathError("the journal " + path_ +
                          " of an interrupted study is there: pass --resume to continue that "
                          "study, or remove the file to start again");
  }
  if (!exists) {
    StagedFile staged(path_, "journal");  // checks the directory, refuses a directory
    staged.Commit(header.dump() + "\t" + Crc32Hex(header.dump()) + "\n");
  }
  std::string content;
  try {
    content = scenes::ReadInputFile(path_, kMaxJournalBytes, "study journal");
  } catch (const scenes::InputError& e) {
    throw OutputPathError(e.what());
  }
  size_t pos = 0, valid_end = 0;
  bool first = true;
  while (pos < content.size()) {
    const size_t nl = content.find('\n', pos);
    if (nl == std::string::npos) break;  // a torn last line: dropped below
    const std::optional<json> j = CheckedLine(content.substr(pos, nl - pos));
    if (first) {
      if (!j || !j->contains("geoloc_journal")) {
        throw OutputPathError(path_ +
                              ": not a geoloc study journal (its first line is not a "
                              "journal header); remove it or choose another path");
      }
      if ((*j)["study"] != study) {
        throw OutputPathError(
            path_ +
            ": this journal belongs to another study (its scenario, overrides, seed or "
            "mode differ: it has " +
            (*j)["study"].dump() + "); remove it or choose another output path");
      }
      first = false;
      valid_end = nl + 1;
    } else if (j) {
      try {
        RunRecord r = RunRecordFromJson(*j);
        loaded_.emplace(r.run_index, std::move(r));
        valid_end = nl + 1;
      } catch (const std::runtime_error&) {
        ++dropped_;
      }
    } else {
      ++dropped_;
    }
    pos = nl + 1;
  }
  if (first) throw OutputPathError(path_ + ": an empty journal; remove it to start again");
  if (pos < content.size()) ++dropped_;
  fd_ = ::open(path_.c_str(), O_WRONLY | O_CLOEXEC);
  if (fd_ < 0 || ::ftruncate(fd_, static_cast<off_t>(valid_end)) != 0 ||
      ::lseek(fd_, 0, SEEK_END) < 0) {
    throw OutputError("cannot append to the journal " + path_ + ": " + std::strerror(errno));
  }
  last_sync_s_ = NowS();
}

RunJournal::~RunJournal() {
  if (fd_ >= 0) {
    ::fsync(fd_);
    ::close(fd_);
  }
}

void RunJournal::WriteLine(const std::string& text) {
  const std::string line = text + "\t" + Crc32Hex(text) + "\n";
  // One write(2) per record: a kill leaves whole lines or a torn last one.
  size_t done = 0;
  while (done < line.size()) {
    const ssize_t n = ::write(fd_, line.data() + done, line.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw OutputError("cannot write the journal " + path_ + ": " + std::strerror(errno));
    done += static_cast<size_t>(n);
  }
}

void RunJournal::Append(const RunRecord& record) {
  const std::string text =
      ToJson(record).dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  const std::lock_guard<std::mutex> lock(mutex_);
  WriteLine(text);
  if (NowS() - last_sync_s_ > 1.0) {
    ::fdatasync(fd_);
    last_sync_s_ = NowS();
  }
}

void RunJournal::Sync() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (fd_ >= 0 && ::fsync(fd_) != 0) {
    throw OutputError("cannot sync the journal " + path_ + ": " + std::strerror(errno));
  }
}

void RunJournal::Remove() {
  const std::lock_guard<std::mutex> lock(mutex_);
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  ::unlink(path_.c_str());
}

}  // namespace geoloc::harness
