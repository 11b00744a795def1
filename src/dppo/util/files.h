// Files dppo writes and reads back: written atomically (a reader sees the old file or the new
// one, never half of one, and a crash cannot leave a truncated file), and, for checkpoints,
// sealed with a checksum over the whole content that is verified before anything parses it.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace dppo {

// CRC-32C (Castagnoli) of `size` bytes.
uint32_t crc32c(const void* data, size_t size);

// Appends the low `bytes` bytes of `value`, little-endian (the byte order of dppo's and
// TFRecord's binary headers).
void append_little_endian(std::string& out, uint64_t value, int bytes);
// The `bytes`-byte little-endian number at `offset` of `in` (the caller checks the bounds).
uint64_t read_little_endian(const std::string& in, size_t offset, int bytes);

// Writes `bytes` to a temporary file beside `path`, fsyncs it, renames it over `path` and fsyncs
// the directory. Throws std::runtime_error naming the path on any failure (the old file stays).
void write_file_atomically(const std::filesystem::path& path, const std::string& bytes);

// The whole content of a regular file. Refuses directories, FIFOs, devices and sockets before
// opening them (a FIFO would block for ever), files larger than max_bytes, and names the path in
// every error.
std::string read_regular_file(const std::filesystem::path& path, uintmax_t max_bytes = UINTMAX_MAX);
inline constexpr uintmax_t kMaxConfigBytes = 1 << 20;  // config files: 1 MB

// A sealed file: "DPPOSEAL", a format version, the payload's length and CRC-32C, the payload.
std::string seal(const std::string& payload);
bool is_sealed(const std::string& bytes);
// The payload of a sealed file; throws std::runtime_error naming `path` and what failed
// (truncated, wrong length, checksum mismatch) when it is damaged.
std::string unseal(const std::string& bytes, const std::filesystem::path& path);

}  // namespace dppo
