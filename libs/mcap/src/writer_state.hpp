#pragma once
// The Writer's state: what is in the file (committed) and what is buffered (the open chunk).
#include "file.hpp"
#include "record_codec.hpp"

#include <mcap/writer.hpp>

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace mcap {

struct Writer::State {
  std::filesystem::path path;
  WriterOptions options;
  detail::Fd fd;
  bool open = false;
  uint64_t offset = 0;    ///< end of the last complete record in the file
  uint32_t data_crc = 0;  ///< crc32 of the bytes [0, offset) (when options.data_section_crc)

  // In the file.
  std::vector<Schema> schemas;    ///< id i + 1 at index i
  std::vector<Channel> channels;  ///< id i at index i
  std::vector<detail::MetadataIndex> metadata_indexes;
  std::vector<ChunkIndex> chunk_indexes;
  Statistics committed;  ///< the statistics of what the file holds
  Statistics live;       ///< committed plus the open chunk

  // The open chunk: its uncompressed records and per-channel message indexes.
  detail::Builder chunk;
  detail::Builder chunk_out;  ///< the chunk record and its indexes as written; kept so its pages are reused
  std::map<uint16_t, detail::MessageIndexEntries> chunk_messages;
  uint64_t chunk_start_time = 0;
  uint64_t chunk_end_time = 0;

  /// Writes the magic and the header. \throws IoError, DiskFullError.
  void start();
  /// Writes `bytes` (complete records of the data section) with one write; on failure
  /// finishes the file as well as it can and throws (see fail()).
  void append(const detail::Bytes& bytes, const std::string& what);
  /// Writes `bytes` without updating data_crc (the caller does).
  void write_out(const detail::Bytes& bytes, const std::string& what);
  /// Writes the open chunk and its message indexes, if it holds any message.
  void write_chunk();
  /// The Data End record, summary, summary offsets, footer and magic for the committed state
  /// (the file is `offset` bytes long).
  detail::Bytes tail() const;
  /// Closes after the write failure `err`: truncates to the last complete record, writes the
  /// tail (or failing that a bare footer) where there is room, and throws DiskFullError (for
  /// ENOSPC, EFBIG, EDQUOT) or IoError naming `what` and the outcome.
  [[noreturn]] void fail(int err, const std::string& what);
  /// \throws std::logic_error when closed.
  void ensure_open() const;
};

}  // namespace mcap
