#pragma once
/// \file Errors of the MCAP reader and writer. Every message names the file and, for
/// malformed input, the byte offset of the record where reading stopped.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace mcap {

/// Malformed or truncated MCAP input. what() reads "<file>: byte <offset>: <reason>".
class FormatError : public std::runtime_error {
 public:
  FormatError(const std::string& file, uint64_t offset, const std::string& reason);
  uint64_t offset() const noexcept { return offset_; }

 private:
  uint64_t offset_ = 0;
};

/// A file that cannot be opened, read or written. what() names the file and errno's text.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The disk (or the process's file size limit) is full. The writer that threw it has
/// truncated the file back to its last complete chunk and, where space allowed, written the
/// summary and footer; the file is valid (or recoverable with mcap::recover) up to there.
class DiskFullError : public IoError {
 public:
  using IoError::IoError;
};

}  // namespace mcap
