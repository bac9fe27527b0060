#include "study_journal.h"

#include <dirent.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <vector>

#include "geoloc/harness/io/atomic_file.h"
#include "geoloc/harness/io/journal_checksum.h"
#include "geoloc/harness/study/sweep.h"
#include "geoloc/scenes/input_file.h"
#include "study_text.h"

namespace geoloc::harness {
namespace study {
namespace {

using nlohmann::json;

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

}  // namespace

std::string PointFile(const std::string& dir, size_t index, const char* ext) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "/point_%05zu.", index);
  return dir + buf + ext;
}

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
  if (text.substr(tab + 1, 8) != Crc32Hex(body)) return std::nullopt;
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

}  // namespace study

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

}  // namespace geoloc::harness
