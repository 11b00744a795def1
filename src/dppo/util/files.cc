#include "dppo/util/files.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <boost/crc.hpp>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

namespace dppo {

namespace {

constexpr char kMagic[8] = {'D', 'P', 'P', 'O', 'S', 'E', 'A', 'L'};
constexpr uint32_t kSealVersion = 1;
constexpr size_t kHeader = sizeof kMagic + 4 + 8 + 4;  // magic, version, length, crc

std::runtime_error failure(const std::filesystem::path& path, const std::string& what) {
  return std::runtime_error(path.string() + ": " + what);
}

void sync_or_throw(int fd, const std::filesystem::path& path) {
  if (fsync(fd) != 0) throw failure(path, std::string("fsync failed: ") + std::strerror(errno));
}

}  // namespace

void append_little_endian(std::string& out, uint64_t value, int bytes) {
  for (int b = 0; b < bytes; ++b) out.push_back(static_cast<char>((value >> (8 * b)) & 0xff));
}

uint64_t read_little_endian(const std::string& in, size_t offset, int bytes) {
  uint64_t value = 0;
  for (int b = 0; b < bytes; ++b) {
    value |= static_cast<uint64_t>(static_cast<unsigned char>(in[offset + b])) << (8 * b);
  }
  return value;
}

uint32_t crc32c(const void* data, size_t size) {
  boost::crc_optimal<32, 0x1EDC6F41, 0xFFFFFFFF, 0xFFFFFFFF, true, true> crc;
  crc.process_bytes(data, size);
  return crc.checksum();
}

void write_file_atomically(const std::filesystem::path& path, const std::string& bytes) {
  // a name of this process and write: two processes writing the same file (two evaluations
  // given one --out) each rename a whole file of their own, the last one wins
  static std::atomic<unsigned> writes{0};
  auto temporary = path;
  temporary += ".tmp." + std::to_string(getpid()) + "." + std::to_string(writes++);
  const int fd = open(temporary.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0644);
  if (fd < 0) throw failure(path, std::string("cannot write: ") + std::strerror(errno));
  size_t written = 0;
  while (written < bytes.size()) {
    const ssize_t n = write(fd, bytes.data() + written, bytes.size() - written);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string reason = std::strerror(errno);
      close(fd);
      unlink(temporary.c_str());
      throw failure(path, "write failed: " + reason);
    }
    written += static_cast<size_t>(n);
  }
  sync_or_throw(fd, temporary);
  close(fd);
  if (rename(temporary.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    unlink(temporary.c_str());
    throw failure(path, "cannot replace: " + reason);
  }
  const auto dir = path.has_parent_path() ? path.parent_path() : std::filesystem::path(".");
  const int dir_fd = open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (dir_fd >= 0) {  // the rename itself reaches the disk
    fsync(dir_fd);
    close(dir_fd);
  }
}

std::string read_regular_file(const std::filesystem::path& path, uintmax_t max_bytes) {
  struct stat info {};
  if (stat(path.c_str(), &info) != 0) {
    throw failure(path, std::string("cannot open: ") + std::strerror(errno));
  }
  if (!S_ISREG(info.st_mode)) {
    throw failure(path, S_ISDIR(info.st_mode) ? "is a directory, expected a file"
                                              : "is not a regular file (FIFO, device or socket)");
  }
  if (static_cast<uintmax_t>(info.st_size) > max_bytes) {
    throw failure(path, "is " + std::to_string(info.st_size) + " bytes, more than the " +
                            std::to_string(max_bytes) + " it may have");
  }
  std::ifstream file(path, std::ios::binary);
  if (!file) throw failure(path, "cannot open for reading");
  std::ostringstream content;
  content << file.rdbuf();
  if (file.bad()) throw failure(path, "read failed");
  return content.str();
}

std::string seal(const std::string& payload) {
  std::string out(kMagic, sizeof kMagic);
  append_little_endian(out, kSealVersion, 4);
  append_little_endian(out, payload.size(), 8);
  append_little_endian(out, crc32c(payload.data(), payload.size()), 4);
  return out + payload;
}

bool is_sealed(const std::string& bytes) {
  return bytes.size() >= sizeof kMagic &&
         bytes.compare(0, sizeof kMagic, kMagic, sizeof kMagic) == 0;
}

std::string unseal(const std::string& bytes, const std::filesystem::path& path) {
  if (!is_sealed(bytes)) throw failure(path, "not a sealed dppo file (no DPPOSEAL header)");
  if (bytes.size() < kHeader) throw failure(path, "damaged: truncated header");
  const uint64_t version = read_little_endian(bytes, sizeof kMagic, 4);
  if (version != kSealVersion) {
    throw failure(path, "unsupported seal version " + std::to_string(version) + " (expected " +
                            std::to_string(kSealVersion) + ")");
  }
  const uint64_t length = read_little_endian(bytes, sizeof kMagic + 4, 8);
  if (length != bytes.size() - kHeader) {
    throw failure(path, "damaged: " + std::to_string(bytes.size() - kHeader) +
                            " bytes of content, the header says " + std::to_string(length) +
                            " (truncated or appended to)");
  }
  const uint32_t expected = static_cast<uint32_t>(read_little_endian(bytes, sizeof kMagic + 12, 4));
  if (crc32c(bytes.data() + kHeader, length) != expected) {
    throw failure(path,
                  "damaged: checksum mismatch (CRC-32C), the content is not what was written");
  }
  return bytes.substr(kHeader);
}

}  // namespace dppo
