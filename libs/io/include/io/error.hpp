#pragma once
/// \file Errors of the file readers and writers. Every malformed input is reported with
/// the file and the line or byte offset where reading stopped.
#include <cstdint>
#include <stdexcept>
#include <string>

namespace msk::io {

/// Where in a file a ParseError happened.
enum class Position { line, byte_offset };

/// Malformed input. what() reads "<file>:<line N|byte N>: <reason>".
class ParseError : public std::runtime_error {
 public:
  ParseError(std::string file, Position kind, uint64_t where, const std::string& reason);
  const std::string& file() const noexcept { return file_; }
  Position kind() const noexcept { return kind_; }
  /// Line number (1-based) or byte offset (0-based), per kind().
  uint64_t where() const noexcept { return where_; }

 private:
  std::string file_;
  Position kind_;
  uint64_t where_;
};

/// A file that cannot be opened, read or written. what() names the file and the reason.
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace msk::io
