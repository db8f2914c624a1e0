#include "chunk.hpp"

namespace mcap::detail {

bool same_schema(const Schema& a, const Schema& b) noexcept {
  return a.id == b.id && a.name == b.name && a.encoding == b.encoding && a.data == b.data;
}

bool same_channel(const Channel& a, const Channel& b) noexcept {
  return a.id == b.id && a.schema_id == b.schema_id && a.topic == b.topic && a.message_encoding == b.message_encoding &&
         a.metadata == b.metadata;
}

void add_schema(std::map<uint16_t, Schema>& schemas, Schema s) {
  if (s.id == 0) return;
  const auto it = schemas.find(s.id);
  if (it == schemas.end()) {
    schemas.emplace(s.id, std::move(s));
  } else if (!same_schema(it->second, s)) {
    throw Malformed("schema " + std::to_string(s.id) + " is defined twice, differently");
  }
}

void add_channel(std::map<uint16_t, Channel>& channels, const std::map<uint16_t, Schema>& schemas, Channel c) {
  if (c.schema_id != 0 && !schemas.contains(c.schema_id)) {
    throw Malformed("channel " + std::to_string(c.id) + " (" + c.topic + ") refers to schema " +
                    std::to_string(c.schema_id) + ", which is not defined before it");
  }
  const auto it = channels.find(c.id);
  if (it == channels.end()) {
    channels.emplace(c.id, std::move(c));
  } else if (!same_channel(it->second, c)) {
    throw Malformed("channel " + std::to_string(c.id) + " is defined twice, differently");
  }
}

Buffer open_chunk(const ChunkRecord& chunk) {
  const Compression c = compression_named(chunk.compression);
  Buffer records = decompress(c, chunk.records, chunk.uncompressed_size);
  if (chunk.uncompressed_crc != 0) {
    const uint32_t crc = crc32(records.span());
    if (crc != chunk.uncompressed_crc) {
      throw Malformed("chunk CRC mismatch (records have CRC " + std::to_string(crc) + ", the chunk says " +
                      std::to_string(chunk.uncompressed_crc) + ")");
    }
  }
  return records;
}

ChunkContents check_chunk(ByteSpan records, const std::map<uint16_t, Schema>& schemas,
                          const std::map<uint16_t, Channel>& channels) {
  ChunkContents out{schemas, channels, 0};
  for_each_record(records, [&](uint8_t op, uint64_t at, ByteSpan content) {
    try {
      switch (static_cast<Op>(op)) {
        case Op::schema:
          add_schema(out.schemas, parse_schema(content));
          break;
        case Op::channel:
          add_channel(out.channels, out.schemas, parse_channel(content));
          break;
        case Op::message: {
          const MessageRef m = parse_message(content);
          if (!out.channels.contains(m.channel_id)) {
            throw Malformed("message on channel " + std::to_string(m.channel_id) + ", which is not defined before it");
          }
          ++out.messages;
          break;
        }
        case Op::header:
        case Op::footer:
        case Op::chunk:
        case Op::message_index:
        case Op::chunk_index:
        case Op::attachment:
        case Op::attachment_index:
        case Op::statistics:
        case Op::metadata:
        case Op::metadata_index:
        case Op::summary_offset:
        case Op::data_end:
          throw Malformed("a " + op_name(op) + " record is not allowed in a chunk");
        default:
          break;  // unknown opcodes are skipped
      }
    } catch (const Malformed& e) {
      throw Malformed(op_name(op) + " record at offset " + std::to_string(at) + " in the chunk: " + e.what());
    }
  });
  return out;
}

}  // namespace mcap::detail
