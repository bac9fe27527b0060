#pragma once
// The study journal directory (private to geoloc_harness): study.json names
// the study; point_NNNNN.journal holds a point's finished runs (the Monte
// Carlo journal) and point_NNNNN.done the whole point, checksummed
// (StudyOptions::journal_dir, docs/outputs.md).
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

namespace geoloc::harness::study {

// DIR/point_NNNNN.EXT.
std::string PointFile(const std::string& dir, size_t index, const char* ext);
// Claims the journal directory for `key`: makes it, or checks that the one
// there is this study's (resume) — otherwise an OutputPathError saying what
// to do.
void ClaimJournalDir(const std::string& dir, const nlohmann::json& key, bool resume);
// The finished point kept at `path`, if it is whole (its crc32 checks) and is
// this point's (`identity`) with this many runs.
std::optional<nlohmann::json> ReadDone(const std::string& path, const nlohmann::json& identity,
                                       int runs, bool need_run_errors);

}  // namespace geoloc::harness::study
