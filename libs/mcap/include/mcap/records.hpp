#pragma once
/// \file The records of an MCAP file (https://mcap.dev/spec), as plain values.
/// Written here (no MCAP library is packaged for Debian 12).
#include <cstddef>
#include <cstdint>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace mcap {

/// Chunk compression. The names on disk are "", "lz4" (LZ4 frame format) and "zstd".
enum class Compression { none, lz4, zstd };

/// The on-disk name of a compression ("" for none).
const char* compression_name(Compression c) noexcept;
/// The compression named `name`. \throws FormatError for an unknown name.
Compression compression_from_name(const std::string& name);

/// A schema record: how the messages of a channel are encoded.
struct Schema {
  uint16_t id = 0;              ///< 1..65535 in a file (0 means "no schema")
  std::string name;             ///< e.g. the IDL scoped type name "msk::MeshPart"
  std::string encoding;         ///< e.g. "omgidl"
  std::vector<std::byte> data;  ///< e.g. the IDL text
};

/// A channel record: one stream of messages of one schema on one topic.
struct Channel {
  uint16_t id = 0;
  uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  ///< e.g. "cdr"
  std::map<std::string, std::string> metadata;
};

/// A message as written: the payload is borrowed.
struct MessageView {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0;      ///< ns; here the receive time
  uint64_t publish_time = 0;  ///< ns; here the writer's source timestamp
  std::span<const std::byte> data;
};

/// A message as read: the payload is owned.
struct Message {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0;
  uint64_t publish_time = 0;
  std::vector<std::byte> data;
};

/// The Statistics record of a file's summary.
struct Statistics {
  uint64_t message_count = 0;
  uint16_t schema_count = 0;
  uint32_t channel_count = 0;
  uint32_t attachment_count = 0;
  uint32_t metadata_count = 0;
  uint32_t chunk_count = 0;
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  std::map<uint16_t, uint64_t> channel_message_counts;
};

/// A Chunk Index record of a file's summary.
struct ChunkIndex {
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  uint64_t chunk_start_offset = 0;
  uint64_t chunk_length = 0;
  std::map<uint16_t, uint64_t> message_index_offsets;
  uint64_t message_index_length = 0;
  std::string compression;
  uint64_t compressed_size = 0;
  uint64_t uncompressed_size = 0;
};

/// A Metadata record (name plus string map), e.g. the recording's session description.
struct Metadata {
  std::string name;
  std::map<std::string, std::string> values;
};

}  // namespace mcap
