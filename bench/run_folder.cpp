#include "bench/run_folder.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <stdexcept>
#include <vector>

namespace ocean::bench {
namespace {

namespace fs = std::filesystem;

// The files a run writes, config.json first (a folder that has it is a complete run).
constexpr const char* kRunFiles[] = {"config.json",   "checkpoint.bin", "metrics.csv",
                                     "metrics.jsonl", "tasks.json",     "timing.csv"};

}  // namespace

std::string run_file_in(const std::string& dir) {
  std::error_code ec;
  for (const char* name : kRunFiles)
    if (fs::exists(fs::path(dir) / name, ec)) return name;
  return "";
}

void refuse_existing_run(const std::string& dir) {
  const std::string file = run_file_in(dir);
  if (!file.empty())
    throw std::invalid_argument(dir + " already holds a run (its " + file +
                                "): continue it with `ocean resume " + dir +
                                "`, give another run_dir, or pass --overwrite to replace it");
}

void remove_run_files(const std::string& dir) {
  for (const char* name : kRunFiles) fs::remove(fs::path(dir) / name);
}

std::string set_aside_run_files(const std::string& dir) {
  std::vector<fs::path> files;
  for (const char* name : kRunFiles)
    if (std::string(name) != "config.json" && fs::exists(fs::path(dir) / name))
      files.push_back(fs::path(dir) / name);
  if (files.empty()) return "";
  fs::path aside;
  for (int n = 1; fs::exists(aside = fs::path(dir) / ("previous-" + std::to_string(n))); ++n) {
  }
  fs::create_directory(aside);
  for (const fs::path& f : files) fs::rename(f, aside / f.filename());
  return aside.string();
}

std::string enclosing_run_folder(const std::string& path) {
  std::error_code ec;
  fs::path dir = fs::weakly_canonical(fs::absolute(path), ec).parent_path();
  if (ec) return "";
  for (;; dir = dir.parent_path()) {
    if (fs::exists(dir / "config.json", ec) || fs::exists(dir / "sweep.json", ec))
      return dir.string();
    if (dir == dir.parent_path()) return "";
  }
}

FolderLock::FolderLock(const std::string& dir, const std::string& file, const std::string& holders,
                       bool inherited_by_children) {
  const std::string path = (fs::path(dir) / file).string();
  fd_ = open(path.c_str(), O_RDWR | O_CREAT | (inherited_by_children ? 0 : O_CLOEXEC), 0644);
  if (fd_ < 0) throw std::runtime_error(path + ": cannot open (" + std::strerror(errno) + ")");
  int locked = flock(fd_, LOCK_EX | LOCK_NB);
  for (int retry = 0; locked != 0 && errno == EWOULDBLOCK && retry < 5; ++retry) {
    usleep(20000);  // a folder_lock_holder probe holds a shared lock for microseconds
    locked = flock(fd_, LOCK_EX | LOCK_NB);
  }
  if (locked != 0) {
    const int error = errno;
    char buf[32] = {};
    const ssize_t n = pread(fd_, buf, sizeof buf - 1, 0);
    close(fd_);
    fd_ = -1;
    if (error != EWOULDBLOCK)
      throw std::runtime_error(path + ": cannot lock (" + std::strerror(error) + ")");
    std::string pid(buf, size_t(std::max<ssize_t>(n, 0)));
    while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
    throw std::runtime_error(
        dir + " is in use: " + (pid.empty() ? "another process" : "pid " + pid) + " holds " + path +
        " (" + holders + "); wait for it to finish or stop it");
  }
  const std::string pid = std::to_string(getpid()) + "\n";
  if (ftruncate(fd_, 0) != 0 || pwrite(fd_, pid.data(), pid.size(), 0) != ssize_t(pid.size())) {
    const int error = errno;
    close(fd_);
    fd_ = -1;
    throw std::runtime_error(path + ": cannot write (" + std::strerror(error) + ")");
  }
}

long folder_lock_holder(const std::string& dir, const std::string& file) {
  const std::string path = (fs::path(dir) / file).string();
  const int fd = open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  long holder = 0;
  if (flock(fd, LOCK_SH | LOCK_NB) == 0) {
    flock(fd, LOCK_UN);
  } else if (errno == EWOULDBLOCK) {
    char buf[32] = {};
    const ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
    holder = n > 0 ? std::strtol(buf, nullptr, 10) : 0;
    if (holder <= 0) holder = -1;
  }
  close(fd);
  return holder;
}

FolderLock::~FolderLock() {
  if (fd_ < 0) return;
  if (ftruncate(fd_, 0) != 0) {  // a stale pid would only mislead a later refusal's message
  }
  close(fd_);
}

RunLock::RunLock(const std::string& run_dir)
    : FolderLock(run_dir, "run.lock", "`ocean train`, `ocean resume` or `ocean sweep run`") {}

}  // namespace ocean::bench
