#pragma once
// Output files appear whole or not at all: written to a temporary name in
// the same directory, then renamed over the target.
#include <string>

namespace geoloc::harness {

// Throws std::runtime_error naming the path on failure.
void WriteFileAtomically(const std::string& path, const std::string& content);

}  // namespace geoloc::harness
