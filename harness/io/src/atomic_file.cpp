#include "geoloc/harness/io/atomic_file.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <random>

namespace geoloc::harness {
namespace fs = std::filesystem;
namespace {

std::string Errno() { return std::strerror(errno); }

// A name no other process or call of this one will pick.
std::string UniqueSuffix() {
  static std::atomic<unsigned> counter{0};
  static const unsigned salt = std::random_device{}();
  char buf[64];
  std::snprintf(buf, sizeof buf, "%ld-%08x-%u", static_cast<long>(::getpid()), salt, counter++);
  return buf;
}

// The absolute, normalised path, without a trailing separator.
fs::path Normal(const std::string& path) {
  fs::path p = fs::absolute(fs::path(path)).lexically_normal();
  if (p.has_parent_path() && p.filename().empty()) p = p.parent_path();
  return p;
}

void WriteAll(int fd, const std::string& content, const std::string& name) {
  size_t done = 0;
  while (done < content.size()) {
    const ssize_t n = ::write(fd, content.data() + done, content.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) throw OutputError("cannot write " + name + ": " + Errno());
    done += static_cast<size_t>(n);
  }
}

// Fsyncs every file and directory under `dir`, then `dir`.
void SyncTree(const fs::path& dir) {
  for (const fs::directory_entry& e : fs::recursive_directory_iterator(dir)) {
    if (e.is_regular_file() || e.is_directory()) SyncPath(e.path().string());
  }
  SyncPath(dir.string());
}

}  // namespace

void SyncPath(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw OutputError("cannot open " + path + " to sync it: " + Errno());
  const int rc = ::fsync(fd);
  const std::string why = rc != 0 ? Errno() : "";
  ::close(fd);
  if (rc != 0) throw OutputError("cannot sync " + path + ": " + why);
}

void RefuseOverwritingInputs(const std::string& path, const std::vector<std::string>& inputs,
                             const std::string& option) {
  std::error_code ec;
  for (const std::string& input : inputs) {
    if (input.empty()) continue;
    const bool same = fs::exists(path, ec) && fs::exists(input, ec)
                          ? fs::equivalent(path, input, ec)
                          : Normal(path) == Normal(input);
    if (same) {
      throw OutputPathError(option + " " + path + ": that is an input (" + input +
                            "); writing there would overwrite it. Choose another path");
    }
  }
}

bool PathWithin(const std::string& path, const std::string& dir) {
  // Both as written and with symbolic links resolved, so neither a relative
  // spelling nor a link hides that the path lies in the directory.
  const auto within = [](const fs::path& p, const fs::path& d) {
    const std::string ps = p.string(), ds = d.string();
    return ps == ds || ps.rfind(ds + "/", 0) == 0;
  };
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(path, ec);
  const bool have_p = !ec;
  const fs::path d = fs::weakly_canonical(dir, ec);
  return within(Normal(path), Normal(dir)) || (have_p && !ec && within(p, d));
}

void RefuseDirectoryHoldingInputs(const std::string& dir, const std::vector<std::string>& inputs,
                                  const std::string& option) {
  for (const std::string& input : inputs) {
    if (!input.empty() && PathWithin(input, dir)) {
      throw OutputPathError(option + " " + dir + ": it holds an input (" + input +
                            "), and the directory is replaced whole by the outputs. Choose "
                            "another directory");
    }
  }
}

StagedFile::StagedFile(std::string path, std::string option)
    : path_(std::move(path)), option_(std::move(option)) {
  const fs::path target(path_);
  std::error_code ec;
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir, ec)) {
    const std::string p = path_;
    path_.clear();
    throw OutputPathError(option_ + " " + p + ": the directory " + dir.string() +
                          " does not exist; create it first or choose another path");
  }
  if (fs::is_directory(target, ec)) {
    const std::string p = path_;
    path_.clear();
    throw OutputPathError(option_ + " " + p + ": that is a directory; give a file name");
  }
  tmp_ = path_ + ".tmp." + UniqueSuffix();
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    const std::string why = Errno(), p = path_;
    path_.clear();
    throw OutputError(option_ + " " + p + ": cannot create a file in " + dir.string() + ": " + why);
  }
}

StagedFile::StagedFile(StagedFile&& o) noexcept
    : path_(std::move(o.path_)),
      option_(std::move(o.option_)),
      tmp_(std::move(o.tmp_)),
      fd_(o.fd_) {
  o.path_.clear();
  o.fd_ = -1;
}

StagedFile& StagedFile::operator=(StagedFile&& o) noexcept {
  if (this != &o) {
    Abandon();
    path_ = std::move(o.path_);
    option_ = std::move(o.option_);
    tmp_ = std::move(o.tmp_);
    fd_ = o.fd_;
    o.path_.clear();
    o.fd_ = -1;
  }
  return *this;
}

StagedFile::~StagedFile() { Abandon(); }

void StagedFile::Abandon() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  if (!path_.empty()) ::unlink(tmp_.c_str());
  path_.clear();
}

void StagedFile::Commit(const std::string& content) {
  if (path_.empty()) throw OutputError("internal: commit of an inactive staged file");
  try {
    WriteAll(fd_, content, tmp_);
    if (::fsync(fd_) != 0) throw OutputError("cannot sync " + tmp_ + ": " + Errno());
    if (::close(fd_) != 0) {
      fd_ = -1;
      throw OutputError("cannot close " + tmp_ + ": " + Errno());
    }
    fd_ = -1;
    if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
      throw OutputError("cannot rename " + tmp_ + " to " + path_ + ": " + Errno());
    }
  } catch (...) {
    Abandon();
    throw;
  }
  const fs::path target(path_);
  path_.clear();  // committed: nothing to remove
  SyncPath(target.has_parent_path() ? target.parent_path().string() : ".");
}

StagedDirectory::StagedDirectory(std::string target, std::string marker_file, std::string option)
    : target_(Normal(target).string()),
      marker_(std::move(marker_file)),
      option_(std::move(option)) {
  const fs::path t(target_);
  std::error_code ec;
  if (!t.has_parent_path() || t == t.root_path()) {
    throw OutputPathError(option_ + " " + target + ": give a directory below the root");
  }
  if (!fs::is_directory(t.parent_path(), ec)) {
    throw OutputPathError(option_ + " " + target + ": the directory " + t.parent_path().string() +
                          " does not exist; create it first or choose another path");
  }
  if (fs::exists(t, ec)) {
    if (!fs::is_directory(t, ec)) {
      throw OutputPathError(option_ + " " + target + ": exists and is not a directory");
    }
    if (!fs::is_empty(t, ec) && !fs::exists(t / marker_, ec)) {
      throw OutputPathError(option_ + " " + target +
                            ": exists and is not a geoloc output directory (it has no " + marker_ +
                            "); its contents would be replaced. Choose a new or empty directory");
    }
  }
  // Stale staging directories of processes that no longer run (killed
  // mid-publish) are removed; those of live processes are left alone.
  const std::string prefix = "." + t.filename().string() + ".staging-";
  for (const fs::directory_entry& e : fs::directory_iterator(t.parent_path(), ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) != 0 && errno == ESRCH) {
      fs::remove_all(e.path(), ec);
    }
  }
  staging_ = (t.parent_path() / (prefix + UniqueSuffix())).string();
  if (!fs::create_directory(staging_, ec)) {
    throw OutputError(option_ + " " + target + ": cannot create a directory in " +
                      t.parent_path().string() + ": " + ec.message());
  }
}

StagedDirectory::~StagedDirectory() {
  if (!published_) {
    std::error_code ec;
    fs::remove_all(staging_, ec);
  }
}

void StagedDirectory::Publish() {
  SyncTree(staging_);
  std::error_code ec;
  const fs::path parent = fs::path(target_).parent_path();
  if (fs::exists(target_, ec)) {
    // One step: the old set and the new swap names, so `target` is always a
    // complete set; the old one is then removed under the staging name.
    if (::renameat2(AT_FDCWD, staging_.c_str(), AT_FDCWD, target_.c_str(), RENAME_EXCHANGE) != 0) {
      throw OutputError(option_ + " " + target_ + ": cannot put the outputs in place: " + Errno());
    }
    published_ = true;
    SyncPath(parent.string());
    fs::remove_all(staging_, ec);
  } else {
    if (std::rename(staging_.c_str(), target_.c_str()) != 0) {
      throw OutputError(option_ + " " + target_ + ": cannot put the outputs in place: " + Errno());
    }
    published_ = true;
    SyncPath(parent.string());
  }
}

void WriteFileAtomically(const std::string& path, const std::string& content) {
  StagedFile(path, "output").Commit(content);
}

}  // namespace geoloc::harness
