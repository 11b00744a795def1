#include "dppo/runner/run_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace dppo {

RunDirLock::RunDirLock(const std::filesystem::path& dir) {
  std::error_code error;
  std::filesystem::create_directories(dir, error);
  if (error || !std::filesystem::is_directory(dir)) {
    throw std::runtime_error(dir.string() + ": cannot be the run directory (" +
                             (error ? error.message() : "not a directory") + ")");
  }
  const auto path = dir / ".lock";
  fd_ = open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) {
    throw std::runtime_error(path.string() + ": cannot open the run lock (" + std::strerror(errno) +
                             ")");
  }
  if (flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char holder[32] = {};
    const ssize_t n = pread(fd_, holder, sizeof holder - 1, 0);
    close(fd_);
    throw std::runtime_error(dir.string() + ": another dppo train (pid " +
                             std::string(holder, n > 0 ? n : 0) +
                             ") is writing into this run directory");
  }
  // the pid only makes the message above friendlier; the lock holds without it
  const std::string pid = std::to_string(getpid());
  if (ftruncate(fd_, 0) == 0) (void)!pwrite(fd_, pid.data(), pid.size(), 0);
}

RunDirLock::~RunDirLock() { close(fd_); }

}  // namespace dppo
