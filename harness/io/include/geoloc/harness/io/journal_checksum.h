#pragma once
// The checksum both journals append to each record (private to
// geoloc_harness): `JSON<TAB>crc32` lines in the Monte Carlo journal
// (run_journal.h), the same in a study's finished points (study_journal.h).
#include <string>

namespace geoloc::harness {

// zlib's crc32 of `text` as 8 lower-case hex digits.
std::string Crc32Hex(const std::string& text);

}  // namespace geoloc::harness
