#include "fuzz_util.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <system_error>

namespace geoloc::fuzz {
namespace {

std::string& TempDir() {
  static std::string dir;
  return dir;
}

void RemoveTempDir() {
  std::error_code ignored;
  if (!TempDir().empty()) std::filesystem::remove_all(TempDir(), ignored);
}

[[noreturn]] void Die(const std::string& what) {
  std::fprintf(stderr, "geoloc fuzz harness: %s: %s\n", what.c_str(), std::strerror(errno));
  std::abort();
}

const std::string& EnsureTempDir() {
  std::string& dir = TempDir();
  if (dir.empty()) {
    const char* base = std::getenv("TMPDIR");
    std::string pattern = std::string(base && *base ? base : "/tmp") + "/geoloc_fuzz_" +
                          std::to_string(getpid()) + "_XXXXXX";
    if (mkdtemp(pattern.data()) == nullptr) Die("cannot make a directory like " + pattern);
    dir = pattern;
    std::atexit(RemoveTempDir);
  }
  return dir;
}

}  // namespace

std::string WriteTempFile(const std::uint8_t* data, std::size_t size,
                          const std::string& extension) {
  const std::string path = EnsureTempDir() + "/input" + extension;
  const int fd = open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
  if (fd < 0) Die("cannot open " + path);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = write(fd, data + done, size - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      Die("cannot write " + path);
    }
    done += static_cast<std::size_t>(n);
  }
  if (close(fd) != 0) Die("cannot close " + path);
  return path;
}

namespace {
bool Verbose() {
  static const bool verbose = std::getenv("GEOLOC_FUZZ_VERBOSE") != nullptr;
  return verbose;
}
}  // namespace

void Rejected(const std::exception& e) {
  if (Verbose()) std::fprintf(stderr, "rejected: %s\n", e.what());
}

void Accepted() {
  if (Verbose()) std::fprintf(stderr, "accepted\n");
}

namespace {

std::uint32_t Crc32(const std::uint8_t* p, std::size_t n) {  // PNG's (ISO 3309) CRC
  static const auto table = [] {
    struct Table {
      std::uint32_t v[256];
    } t{};
    for (std::uint32_t i = 0; i < 256; ++i) {
      std::uint32_t c = i;
      for (int k = 0; k < 8; ++k) c = (c & 1) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t.v[i] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) c = table.v[(c ^ p[i]) & 0xFF] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

}  // namespace

void FixPngCrcs(std::uint8_t* data, std::size_t size) {
  static const std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (size < 8 || std::memcmp(data, kSignature, 8) != 0) return;
  std::size_t at = 8;
  while (at + 12 <= size) {
    const std::uint64_t length =
        (std::uint64_t{data[at]} << 24) | (data[at + 1] << 16) | (data[at + 2] << 8) | data[at + 3];
    if (length > size - at - 12) return;  // a truncated chunk: left as it is
    const std::uint32_t crc = Crc32(data + at + 4, 4 + length);
    std::uint8_t* out = data + at + 8 + length;
    out[0] = static_cast<std::uint8_t>(crc >> 24);
    out[1] = static_cast<std::uint8_t>(crc >> 16);
    out[2] = static_cast<std::uint8_t>(crc >> 8);
    out[3] = static_cast<std::uint8_t>(crc);
    at += 12 + length;
  }
}

}  // namespace geoloc::fuzz
