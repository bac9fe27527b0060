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

}  // namespace geoloc::fuzz
