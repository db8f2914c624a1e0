#pragma once
// POSIX file access with real errno values: an owning file descriptor, positioned reads and
// whole-buffer writes that report the errno of a failure instead of throwing.
#include "wire.hpp"

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>

namespace mcap::detail {

/// An owned file descriptor, closed on destruction.
class Fd {
 public:
  Fd() = default;
  explicit Fd(int fd) noexcept : fd_(fd) {}
  ~Fd() { reset(); }
  Fd(Fd&& o) noexcept : fd_(o.fd_) { o.fd_ = -1; }
  Fd& operator=(Fd&& o) noexcept;
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  int get() const noexcept { return fd_; }
  explicit operator bool() const noexcept { return fd_ >= 0; }
  /// Closes now; returns 0 or the errno of close(2).
  int close() noexcept;

 private:
  void reset() noexcept;
  int fd_ = -1;
};

/// "<file>: <what>: <strerror(err)>".
std::string errno_text(const std::filesystem::path& file, const std::string& what, int err);

/// Opens `file` for reading. \throws IoError.
Fd open_read(const std::filesystem::path& file);
/// Creates or truncates `file` for writing. \throws IoError.
Fd open_write(const std::filesystem::path& file);
/// The size of the open file. \throws IoError.
uint64_t file_size(const Fd& fd, const std::filesystem::path& file);

/// Reads `size` bytes at `offset` into `out`. Returns false when the file ends first.
/// \throws IoError for a read error.
bool read_at(const Fd& fd, const std::filesystem::path& file, uint64_t offset, std::byte* out, uint64_t size);

/// The `size` bytes at `offset`. \throws Malformed when the file ends first or `size` is
/// over kMaxRecordBytes; IoError for a read error.
Buffer read_buffer(const Fd& fd, const std::filesystem::path& file, uint64_t offset, uint64_t size);

/// Writes all of `data` at the file position, looping over partial writes. Returns 0 or
/// the errno of the write that failed (part of `data` may then be in the file).
int write_all(const Fd& fd, ByteSpan data) noexcept;
/// Writes `pieces` one after another with writev(2), as write_all does one buffer.
int write_all(const Fd& fd, std::span<const ByteSpan> pieces) noexcept;
/// Cuts the file to `size` bytes and moves the file position there. Returns 0 or errno.
int truncate_to(const Fd& fd, uint64_t size) noexcept;

}  // namespace mcap::detail
