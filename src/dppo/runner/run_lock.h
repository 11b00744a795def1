// An exclusive lock on a run directory (DIR/.lock) for as long as a trainer runs: a second trainer
// on the same directory is refused. The kernel drops the lock when the process ends, however it
// ends, so a killed trainer never leaves a stale lock behind.
#pragma once

#include <filesystem>

namespace dppo {

class RunDirLock {
 public:
  // Throws std::runtime_error naming the directory (and the holder's pid) if it is locked.
  explicit RunDirLock(const std::filesystem::path& dir);
  ~RunDirLock();
  RunDirLock(const RunDirLock&) = delete;
  RunDirLock& operator=(const RunDirLock&) = delete;

 private:
  int fd_ = -1;
};

}  // namespace dppo
