#include "geoloc/scenes/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace geoloc::scenes {
namespace {

std::string Mib(std::uint64_t bytes) { return std::to_string(bytes >> 20) + " MiB"; }

std::string KindOf(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO";
  if (S_ISSOCK(mode)) return "a socket";
  return "not a regular file";
}

// Checks the open descriptor (not the name, which could change under us).
void CheckStat(const struct stat& st, const std::string& path, std::uint64_t max_bytes,
               const std::string& what) {
  if (!S_ISREG(st.st_mode)) {
    throw InputError(path + ": cannot read the " + what + ": it is " + KindOf(st.st_mode) +
                     "; give a regular file");
  }
  if (static_cast<std::uint64_t>(st.st_size) > max_bytes) {
    throw InputError(path + ": the " + what + " is " + std::to_string(st.st_size) +
                     " bytes, over the limit of " + Mib(max_bytes) + "; give a smaller file");
  }
}

}  // namespace

void CheckInputFile(const std::string& path, std::uint64_t max_bytes, const std::string& what) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    throw InputError(path + ": cannot read the " + what + " (" + std::strerror(errno) + ")");
  }
  CheckStat(st, path, max_bytes, what);
}

std::string ReadInputFile(const std::string& path, std::uint64_t max_bytes,
                          const std::string& what) {
  // O_NONBLOCK: opening a FIFO with no writer must not block; the fstat
  // below refuses it anyway.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    throw InputError(path + ": cannot read the " + what + " (" + std::strerror(errno) + ")");
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    throw InputError(path + ": cannot read the " + what + " (" + std::strerror(errno) + ")");
  }
  CheckStat(st, path, max_bytes, what);
  std::string content;
  content.resize(static_cast<size_t>(st.st_size));
  size_t got = 0;
  // A file that grows while we read is cut at the size fstat gave.
  while (got < content.size()) {
    const ssize_t n = ::read(fd, content.data() + got, content.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      throw InputError(path + ": cannot read the " + what + " (" + std::strerror(errno) + ")");
    }
    if (n == 0) break;  // shrank under us
    got += static_cast<size_t>(n);
  }
  content.resize(got);
  return content;
}

}  // namespace geoloc::scenes
