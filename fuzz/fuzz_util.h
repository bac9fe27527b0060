#pragma once
// Shared by the fuzz targets: a private temporary file per process for the
// readers that take a path, the rule for which exceptions are expected, and
// the PNG CRC repair of the image targets' mutators.
#include <cstddef>
#include <cstdint>
#include <exception>
#include <initializer_list>
#include <string>

namespace geoloc::fuzz {

// Writes `data` to `<dir>/input<extension>` and returns that path. `<dir>` is
// made once per process under $TMPDIR (or /tmp) as geoloc_fuzz_<pid>_XXXXXX
// and removed at exit; every call overwrites the same file, so an image or
// buffer the input names by a relative URI resolves inside that directory.
std::string WriteTempFile(const std::uint8_t* data, std::size_t size, const std::string& extension);

// Prints "rejected: <message>" to stderr when GEOLOC_FUZZ_VERBOSE is set (to
// see what a seed or an artifact runs into; off while fuzzing), and
// "accepted" for an input the reader took (Accepted()).
void Rejected(const std::exception& e);
void Accepted();

// Rewrites the CRC of each complete chunk of a PNG in place (nothing when
// `data` is not a PNG). libpng checks every chunk's CRC, so nearly every
// mutation of a PNG would die at the first chunk; the PNG-reading targets
// call this from their custom mutator so that mutated headers (sizes, bit
// depths, colour types) reach the decoder and our checks.
void FixPngCrcs(std::uint8_t* data, std::size_t size);

}  // namespace geoloc::fuzz
