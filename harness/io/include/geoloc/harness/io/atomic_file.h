#pragma once
// Output files appear whole or not at all, and are claimed before any work
// starts. A StagedFile reserves a uniquely named temporary beside its target
// when it is made (so an unwritable directory, or a target that is one of
// the inputs, fails before a long study runs); Commit writes it, fsyncs it,
// renames it over the target and fsyncs the directory. A StagedDirectory
// does the same for a directory of outputs: it is swapped in as one unit.
// Anything not committed is removed when the object goes away.
#include <stdexcept>
#include <string>
#include <vector>

namespace geoloc::harness {

// Thrown when an output cannot be claimed or written; its message names the
// path and the option that chose it. The CLI maps it to exit code 5, except
// where the path itself is bad input (then OutputPathError, exit code 2).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The output path itself is wrong: its directory is missing, or it names an
// input. A subclass so the CLI can call it bad input.
class OutputPathError : public OutputError {
 public:
  using OutputError::OutputError;
};

// Throws OutputPathError if `path` is one of `inputs` (the same file, by
// device and inode when both exist, else by normalised absolute path).
// `option` names the flag in the message ("--json").
void RefuseOverwritingInputs(const std::string& path, const std::vector<std::string>& inputs,
                             const std::string& option);

// Whether `path` is `dir` or lies below it (as written, or with symbolic
// links resolved).
bool PathWithin(const std::string& path, const std::string& dir);

// Throws OutputPathError if `dir`, a directory of outputs that will be
// replaced whole, is one of `inputs` or holds one.
void RefuseDirectoryHoldingInputs(const std::string& dir, const std::vector<std::string>& inputs,
                                  const std::string& option);

class StagedFile {
 public:
  StagedFile() = default;
  // Reserves `path`.tmp.<pid>.<n> (O_EXCL). Throws OutputPathError naming
  // `option` when the directory does not exist or `path` is a directory, and
  // OutputError when the temporary cannot be created.
  StagedFile(std::string path, std::string option);
  StagedFile(StagedFile&& other) noexcept;
  StagedFile& operator=(StagedFile&& other) noexcept;
  StagedFile(const StagedFile&) = delete;
  StagedFile& operator=(const StagedFile&) = delete;
  ~StagedFile();

  bool active() const { return !path_.empty(); }
  const std::string& path() const { return path_; }
  // Writes `content`, fsyncs, renames over the target, fsyncs the directory.
  void Commit(const std::string& content);

 private:
  void Abandon() noexcept;
  std::string path_, option_, tmp_;
  int fd_ = -1;
};

class StagedDirectory {
 public:
  // Makes a uniquely named staging directory beside `target` (same file
  // system, so the final rename is atomic). Throws OutputPathError when the
  // parent of `target` does not exist, or `target` exists and is not a
  // directory that geoloc wrote (one holding `marker_file`, or empty).
  StagedDirectory(std::string target, std::string marker_file, std::string option);
  StagedDirectory(const StagedDirectory&) = delete;
  StagedDirectory& operator=(const StagedDirectory&) = delete;
  ~StagedDirectory();

  // Where to write the files that will appear in `target`.
  const std::string& staging() const { return staging_; }
  // Fsyncs every file in the staging directory and the directory itself,
  // then puts it in place of `target` in one rename (renameat2
  // RENAME_EXCHANGE when `target` exists, so a reader always sees the old
  // complete set or the new one), and removes the old set.
  void Publish();

 private:
  std::string target_, marker_, option_, staging_;
  bool published_ = false;
};

// Writes `content` to `path` atomically (a StagedFile committed at once).
// Throws OutputError naming the path on failure.
void WriteFileAtomically(const std::string& path, const std::string& content);

// Fsyncs a file or directory by path; throws OutputError on failure.
void SyncPath(const std::string& path);

}  // namespace geoloc::harness
