#pragma once
// What the commands that write a run folder check before they touch it: that `ocean train`
// does not replace a run already there, that an output path of a command that only reads a run
// lies outside every run folder, and that one writer at a time works on a folder (FolderLock:
// an flock on a lock file that records the holder's pid; `ocean train`, `ocean resume` and
// `ocean sweep run` take RUN_DIR/run.lock, `ocean sweep` takes SWEEP_DIR/sweep.lock).

#include <string>

namespace ocean::bench {

/// The first file of a run in `dir` (config.json, checkpoint.bin, metrics.csv, metrics.jsonl,
/// tasks.json, timing.csv), or "" when it holds none (or does not exist).
std::string run_file_in(const std::string& dir);

/// Throws std::invalid_argument when `dir` already holds a run, naming the folder, the file
/// found and what to do instead (`ocean resume DIR`, another run_dir, or --overwrite).
void refuse_existing_run(const std::string& dir);

/// Removes the files of a run from `dir` (a deliberate `ocean train ... --overwrite`).
void remove_run_files(const std::string& dir);

/// Moves the files a run wrote (all of run_file_in's but config.json) from `dir` into the
/// first free `dir`/previous-N/ and returns that folder, or "" when there were none. For a run
/// that must start again from its config (its checkpoint was lost with its machine): what it
/// had logged is kept, not overwritten.
std::string set_aside_run_files(const std::string& dir);

/// The run or sweep folder (one holding config.json or sweep.json) that `path` lies in, found
/// from `path`'s folder upwards after resolving it canonically (symbolic links, "..");
/// "" when there is none.
std::string enclosing_run_folder(const std::string& path);

/// An exclusive flock on `dir`/`file` (created; `dir` must exist), taken without waiting:
/// when another process holds it, a std::runtime_error in one line names the folder, the pid
/// recorded in the lock file and `holders` (who takes this lock). The holder writes its pid
/// into the file; released (and the file emptied) when the object is destroyed.
class FolderLock {
 public:
  FolderLock(const std::string& dir, const std::string& file, const std::string& holders,
             bool inherited_by_children = false);
  ~FolderLock();
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;
  /// Keeps the lock until this process and the children that inherited it have exited.
  void keep_until_exit() { fd_ = -1; }

 private:
  int fd_ = -1;
};

/// Whether a process holds the FolderLock `dir`/`file` now: the pid recorded in the file, -1 when
/// it is held but records none, 0 when it is free or there is no such file. Reads only (the file
/// is opened read-only, never created); its probe, a shared flock of a few microseconds, is why
/// FolderLock retries briefly before it refuses.
long folder_lock_holder(const std::string& dir, const std::string& file);

/// The lock of a run folder, RUN_DIR/run.lock, taken by every command that writes a run
/// (`ocean train`, `ocean resume`, `ocean sweep run`).
class RunLock : public FolderLock {
 public:
  explicit RunLock(const std::string& run_dir);
};

}  // namespace ocean::bench
