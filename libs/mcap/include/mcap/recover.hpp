#pragma once
/// \file Rebuilding the index and summary of an MCAP file that was not closed.
#include <mcap/reader.hpp>
#include <mcap/writer.hpp>

#include <filesystem>

namespace mcap {

/// What recover() did.
struct RecoverReport {
  ScanReport scan;  ///< what the damaged file held
  uint64_t messages_written = 0;
};

/// Rebuilds a readable, indexed file from a damaged or unclosed one: every schema, channel,
/// metadata record and every message of every complete chunk of `in` is written to `out`
/// (a new file with message indexes, summary and footer). `out` may equal `in`: the file
/// is then replaced atomically. \throws IoError, DiskFullError; FormatError when `in` does not
/// start with the MCAP magic (an empty or shorter prefix of it counts as a recording that
/// died before writing anything, and gives an empty file).
RecoverReport recover(const std::filesystem::path& in, const std::filesystem::path& out,
                      const WriterOptions& options = {});

}  // namespace mcap
