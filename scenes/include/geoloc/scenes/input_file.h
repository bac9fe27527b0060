#pragma once
// Reading what a user hands us: every file is bounded before it is read.
// Only regular files are read (a FIFO, a device such as /dev/zero or a
// directory is refused by name), and no more than a stated cap, so hostile
// input fails at once with a message instead of hanging or exhausting memory.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace geoloc::scenes {

// Thrown for any problem with the user's input: a file, a field or an
// option. Its message names the file (and line or field) and says what would
// fix it. The command line maps it to exit code 2 (app/exit_codes.h).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Caps on input files, bytes. Each is far above any real file of its kind
// and far below what would hurt the machine.
inline constexpr std::uint64_t kMaxScenarioBytes = 4ull << 20;     // 4 MiB of YAML
inline constexpr std::uint64_t kMaxGltfBytes = 512ull << 20;       // a glTF or .glb and each buffer
inline constexpr std::uint64_t kMaxImageFileBytes = 512ull << 20;  // a texture file

// The whole of `path`, which must be a regular file of at most `max_bytes`.
// `what` names the file's role in errors ("scenario file", "glTF buffer").
// Throws InputError naming the path, what it is, and the cap.
std::string ReadInputFile(const std::string& path, std::uint64_t max_bytes,
                          const std::string& what);

// Throws InputError unless `path` is a regular file of at most `max_bytes`
// (for readers such as OpenImageIO that open the file themselves).
void CheckInputFile(const std::string& path, std::uint64_t max_bytes, const std::string& what);

}  // namespace geoloc::scenes
