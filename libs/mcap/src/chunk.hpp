#pragma once
// Reading chunks (shared by scan and Reader): decompress and CRC-check the records, validate
// every record inside before any message is delivered, then walk the messages.
#include "codec.hpp"
#include "record_codec.hpp"

#include <mcap/records.hpp>

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace mcap::detail {

/// A record that does not fit in its section; `at` is its offset in the section.
class RecordOverrun : public Malformed {
 public:
  RecordOverrun(uint64_t at, const std::string& reason) : Malformed(reason), at(at) {}
  uint64_t at = 0;
};

/// Calls fn(opcode, offset, content) for every record in `records` (a sequence of
/// <opcode><length><content>). \throws RecordOverrun for a record running past the end.
template <class F>
void for_each_record(ByteSpan records, F&& fn) {
  uint64_t at = 0;
  while (at < records.size()) {
    const uint64_t left = records.size() - at;
    if (left < kRecordPrefix) {
      throw RecordOverrun(at, "record at offset " + std::to_string(at) + ": " + std::to_string(left) +
                                  " bytes left, too few for a record header");
    }
    uint8_t op = 0;
    uint64_t length = 0;
    read_prefix(records.data() + at, op, length);
    if (length > left - kRecordPrefix) {
      throw RecordOverrun(at, op_name(op) + " record at offset " + std::to_string(at) + ": length " +
                                  std::to_string(length) + " runs past the end (" +
                                  std::to_string(left - kRecordPrefix) + " bytes left)");
    }
    fn(op, at, records.subspan(at + kRecordPrefix, length));
    at += kRecordPrefix + length;
  }
}

bool same_schema(const Schema& a, const Schema& b) noexcept;
bool same_channel(const Channel& a, const Channel& b) noexcept;

/// Adds `s` to `schemas` (schema id 0 is ignored, as the spec asks). \throws Malformed when
/// the id is already defined differently.
void add_schema(std::map<uint16_t, Schema>& schemas, Schema s);
/// Adds `c` to `channels`. \throws Malformed when its schema is unknown or the id is already
/// defined differently.
void add_channel(std::map<uint16_t, Channel>& channels, const std::map<uint16_t, Schema>& schemas, Channel c);

/// The uncompressed, CRC-checked records of `chunk` (the CRC is skipped when the field is 0).
/// \throws Malformed.
Buffer open_chunk(const ChunkRecord& chunk);

/// The schemas, channels and message count of a chunk whose records check_chunk accepted.
struct ChunkContents {
  std::map<uint16_t, Schema> schemas;    ///< `schemas` plus those defined in the chunk
  std::map<uint16_t, Channel> channels;  ///< `channels` plus those defined in the chunk
  uint64_t messages = 0;
};

/// Validates every record of uncompressed chunk `records`: only Schema, Channel and Message
/// records (unknown opcodes are skipped), each well formed, every message on a channel
/// defined before it. \throws Malformed naming the record's offset in the chunk.
ChunkContents check_chunk(ByteSpan records, const std::map<uint16_t, Schema>& schemas,
                          const std::map<uint16_t, Channel>& channels);

/// Calls fn(MessageRef) for every Message record of `records` (which check_chunk accepted).
template <class F>
void for_each_chunk_message(ByteSpan records, F&& fn) {
  for_each_record(records, [&](uint8_t op, uint64_t, ByteSpan content) {
    if (op == static_cast<uint8_t>(Op::message)) fn(parse_message(content));
  });
}

}  // namespace mcap::detail
