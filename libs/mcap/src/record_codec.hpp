#pragma once
// Encoding and decoding of the individual MCAP records (field layouts of the spec). The
// parse_* functions take a record's content (after opcode and length) and throw Malformed;
// trailing bytes after the known fields are ignored, as the spec asks of readers.
#include "wire.hpp"

#include <mcap/records.hpp>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace mcap::detail {

struct Header {
  std::string profile;
  std::string library;
};

struct Footer {
  uint64_t summary_start = 0;
  uint64_t summary_offset_start = 0;
  uint32_t summary_crc = 0;
};

/// A Chunk record with its records still compressed (a view into the record content).
struct ChunkRecord {
  uint64_t message_start_time = 0;
  uint64_t message_end_time = 0;
  uint64_t uncompressed_size = 0;
  uint32_t uncompressed_crc = 0;
  std::string compression;
  ByteSpan records;
};

/// A Message record whose payload is a view into the record content.
struct MessageRef {
  uint16_t channel_id = 0;
  uint32_t sequence = 0;
  uint64_t log_time = 0;
  uint64_t publish_time = 0;
  ByteSpan data;
};

struct MetadataIndex {
  uint64_t offset = 0;
  uint64_t length = 0;
  std::string name;
};

struct SummaryOffset {
  uint8_t group_opcode = 0;
  uint64_t group_start = 0;
  uint64_t group_length = 0;
};

/// One channel's Message Index: (log_time, offset in the uncompressed chunk) pairs.
using MessageIndexEntries = std::vector<std::pair<uint64_t, uint64_t>>;

void put_header(Builder& b, const Header& h);
void put_footer(Builder& b, const Footer& f);
void put_schema(Builder& b, const Schema& s);
void put_channel(Builder& b, const Channel& c);
void put_message(Builder& b, const MessageView& m);
/// A Message record of `m` without its data, whose length counts `data_size` bytes of data
/// that follow it in the file (laid there from elsewhere).
void put_message_head(Builder& b, const MessageView& m, uint64_t data_size);
/// A Chunk record up to its (already compressed) records, `records_size` bytes which the
/// caller writes right after it (c.records is not read): a chunk is megabytes, and copying it
/// behind its header would cost a pass.
void put_chunk_head(Builder& b, const ChunkRecord& c, uint64_t records_size);
void put_message_index(Builder& b, uint16_t channel_id, const MessageIndexEntries& entries);
void put_chunk_index(Builder& b, const ChunkIndex& c);
void put_statistics(Builder& b, const Statistics& s);
void put_metadata(Builder& b, const Metadata& m);
void put_metadata_index(Builder& b, const MetadataIndex& m);
void put_summary_offset(Builder& b, const SummaryOffset& s);
void put_data_end(Builder& b, uint32_t data_section_crc);

Header parse_header(ByteSpan content);
/// The footer is not extensible: the content must be exactly 20 bytes.
Footer parse_footer(ByteSpan content);
Schema parse_schema(ByteSpan content);
Channel parse_channel(ByteSpan content);
MessageRef parse_message(ByteSpan content);
ChunkRecord parse_chunk(ByteSpan content);
ChunkIndex parse_chunk_index(ByteSpan content);
Statistics parse_statistics(ByteSpan content);
Metadata parse_metadata(ByteSpan content);
MetadataIndex parse_metadata_index(ByteSpan content);

/// The owned Message of a view.
Message to_message(const MessageRef& m);

}  // namespace mcap::detail
