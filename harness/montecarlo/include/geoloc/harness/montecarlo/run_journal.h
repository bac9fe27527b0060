#pragma once
// The journal of a study: an append-only file of finished Monte Carlo runs,
// so an interrupted study (SIGINT, SIGKILL, a scheduler's time limit) resumes
// without recomputing them. One line per record, `JSON<TAB>crc32`, the CRC
// (zlib's) over the JSON text: a record cut short by a kill, or damaged,
// fails its check and is dropped, never half-read. The first record names the
// study (scenario, overrides, seed, mode), so a journal is never resumed
// into another study. Doubles are stored so they read back bit for bit,
// which keeps a resumed study's outputs byte-identical to an uninterrupted one.
#include <cstdint>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "geoloc/harness/evaluation/detection_stats.h"
#include "geoloc/harness/evaluation/evaluation.h"

namespace geoloc::harness {

// What one finished run left: its result, or why it could not be run.
struct RunRecord {
  std::uint64_t run_index = 0;
  bool failed = false;          // the run threw: no result
  std::string failure_cause;    // "bad_input", "out_of_memory", "internal_error"
  std::string failure_message;  // the exception's text
  RunResult result;             // when !failed: the fields the study's outputs read
  DetectionStats detection;     // rendered runs: this run's detections
};

nlohmann::json ToJson(const RunRecord& record);
// Throws std::runtime_error on a record of the wrong shape.
RunRecord RunRecordFromJson(const nlohmann::json& j);

class RunJournal {
 public:
  // Opens `path`. When it exists, `resume` must be true (else OutputPathError
  // saying to pass --resume or remove it), its first record must name
  // `study`, and its valid records are loaded; the file is cut after the
  // last valid record so appends never follow a torn line. When it does not
  // exist, it is created with the study record. Throws OutputError /
  // OutputPathError (atomic_file.h) naming the path.
  RunJournal(std::string path, nlohmann::json study, bool resume);
  ~RunJournal();
  RunJournal(const RunJournal&) = delete;
  RunJournal& operator=(const RunJournal&) = delete;

  const std::string& path() const { return path_; }
  // Records read back at open, by run index (the first of any duplicates).
  const std::map<std::uint64_t, RunRecord>& loaded() const { return loaded_; }
  int dropped_records() const { return dropped_; }  // failed their check at open

  // Appends one record (thread-safe). Written with one write(2), so a killed
  // process leaves whole records; fsynced at most once a second and by Sync().
  void Append(const RunRecord& record);
  void Sync();
  // Removes the file (the study finished and its outputs are written).
  void Remove();

 private:
  void WriteLine(const std::string& json_text);
  std::string path_;
  int fd_ = -1;
  std::mutex mutex_;
  std::map<std::uint64_t, RunRecord> loaded_;
  int dropped_ = 0;
  double last_sync_s_ = 0.0;
};

}  // namespace geoloc::harness
