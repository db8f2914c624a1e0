#pragma once
/// \file Reading MCAP files. Hostile-input safe: a corrupt or truncated file gives a
/// FormatError naming the byte offset, or (for scan) a report of where it stopped; no
/// input makes the reader crash, hang or allocate more than the file's size allows.
#include <mcap/errors.hpp>
#include <mcap/records.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace mcap {

/// The summary section of a complete file.
struct Summary {
  std::map<uint16_t, Schema> schemas;
  std::map<uint16_t, Channel> channels;
  std::optional<Statistics> statistics;
  std::vector<ChunkIndex> chunk_indexes;
  std::vector<Metadata> metadata;  ///< read from the data section through the metadata indexes
};

/// What a linear scan of a possibly damaged file found.
struct ScanReport {
  std::map<uint16_t, Schema> schemas;
  std::map<uint16_t, Channel> channels;
  std::vector<Metadata> metadata;
  uint64_t complete_chunks = 0;        ///< chunks read whole with a good CRC
  uint64_t messages = 0;               ///< messages delivered (in complete chunks or outside chunks)
  uint64_t valid_end = 0;              ///< offset just past the last good record
  bool has_footer = false;             ///< the file ended in a well-formed footer and magic
  std::optional<std::string> stopped;  ///< why the scan stopped early ("byte N: reason"), if it did
};

/// Called for every message in file order with its channel (which precedes it in the file).
using MessageCallback = std::function<void(const Channel& channel, const Message& message)>;

/// Reads every record of `file` from the start, delivering the messages of each complete,
/// CRC-checked chunk (and any outside chunks). Stops at the first truncated or corrupt
/// record and reports where; never throws for bad content.
/// \throws IoError when the file cannot be opened or read.
ScanReport scan(const std::filesystem::path& file, const MessageCallback& on_message = {});

/// A complete MCAP file opened through its footer and summary.
class Reader {
 public:
  /// Opens `file`, checks both magics and reads the footer and summary (checking the
  /// summary CRC). \throws IoError; FormatError when the file has no valid summary
  /// (a recording that was not closed: use scan() or recover()).
  explicit Reader(const std::filesystem::path& file);
  ~Reader();
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  const Summary& summary() const noexcept;
  /// Delivers every message in file order (chunk by chunk via the chunk indexes; each
  /// chunk's CRC checked). Messages outside chunks are not indexed, so only scan() sees them
  /// (our Writer never writes any). \throws FormatError for a corrupt chunk.
  void for_each_message(const MessageCallback& on_message) const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace mcap
