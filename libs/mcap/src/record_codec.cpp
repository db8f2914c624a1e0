#include "record_codec.hpp"

namespace mcap::detail {
namespace {

// A Map<uint16, uint64> (channel message counts, message index offsets).
void put_id_map(Builder& b, const std::map<uint16_t, uint64_t>& m) {
  b.u32(static_cast<uint32_t>(m.size() * 10));
  for (const auto& [id, value] : m) {
    b.u16(id);
    b.u64(value);
  }
}

std::map<uint16_t, uint64_t> id_map(Cursor& c, const char* what) {
  Cursor entries(c.bytes32(what));
  std::map<uint16_t, uint64_t> out;
  while (entries.remaining() > 0) {
    const uint16_t id = entries.u16(what);
    out.insert_or_assign(id, entries.u64(what));
  }
  return out;
}

}  // namespace

void put_header(Builder& b, const Header& h) {
  const size_t r = b.begin_record(Op::header);
  b.string(h.profile);
  b.string(h.library);
  b.end_record(r);
}

void put_footer(Builder& b, const Footer& f) {
  const size_t r = b.begin_record(Op::footer);
  b.u64(f.summary_start);
  b.u64(f.summary_offset_start);
  b.u32(f.summary_crc);
  b.end_record(r);
}

void put_schema(Builder& b, const Schema& s) {
  const size_t r = b.begin_record(Op::schema);
  b.u16(s.id);
  b.string(s.name);
  b.string(s.encoding);
  if (s.data.size() > UINT32_MAX) throw std::length_error("MCAP schema data longer than 4 GiB");
  b.u32(static_cast<uint32_t>(s.data.size()));
  b.raw(s.data);
  b.end_record(r);
}

void put_channel(Builder& b, const Channel& c) {
  const size_t r = b.begin_record(Op::channel);
  b.u16(c.id);
  b.u16(c.schema_id);
  b.string(c.topic);
  b.string(c.message_encoding);
  b.string_map(c.metadata);
  b.end_record(r);
}

namespace {

/// A Message record's fields before its data; returns the record's handle.
size_t begin_message(Builder& b, const MessageView& m) {
  const size_t r = b.begin_record(Op::message);
  b.u16(m.channel_id);
  b.u32(m.sequence);
  b.u64(m.log_time);
  b.u64(m.publish_time);
  return r;
}

}  // namespace

void put_message(Builder& b, const MessageView& m) {
  const size_t r = begin_message(b, m);
  b.raw(m.data);
  b.end_record(r);
}

void put_message_head(Builder& b, const MessageView& m, uint64_t data_size) {
  b.end_record(begin_message(b, m), data_size);
}

void put_chunk_head(Builder& b, const ChunkRecord& c, uint64_t records_size) {
  const size_t r = b.begin_record(Op::chunk);
  b.u64(c.message_start_time);
  b.u64(c.message_end_time);
  b.u64(c.uncompressed_size);
  b.u32(c.uncompressed_crc);
  b.string(c.compression);
  b.u64(records_size);
  b.end_record(r, records_size);  // the records follow in the file, not in `b`
}

void put_message_index(Builder& b, uint16_t channel_id, const MessageIndexEntries& entries) {
  const size_t r = b.begin_record(Op::message_index);
  b.u16(channel_id);
  if (entries.size() * 16 > UINT32_MAX) throw std::length_error("MCAP message index longer than 4 GiB");
  b.u32(static_cast<uint32_t>(entries.size() * 16));
  for (const auto& [log_time, offset] : entries) {
    b.u64(log_time);
    b.u64(offset);
  }
  b.end_record(r);
}

void put_chunk_index(Builder& b, const ChunkIndex& c) {
  const size_t r = b.begin_record(Op::chunk_index);
  b.u64(c.message_start_time);
  b.u64(c.message_end_time);
  b.u64(c.chunk_start_offset);
  b.u64(c.chunk_length);
  put_id_map(b, c.message_index_offsets);
  b.u64(c.message_index_length);
  b.string(c.compression);
  b.u64(c.compressed_size);
  b.u64(c.uncompressed_size);
  b.end_record(r);
}

void put_statistics(Builder& b, const Statistics& s) {
  const size_t r = b.begin_record(Op::statistics);
  b.u64(s.message_count);
  b.u16(s.schema_count);
  b.u32(s.channel_count);
  b.u32(s.attachment_count);
  b.u32(s.metadata_count);
  b.u32(s.chunk_count);
  b.u64(s.message_start_time);
  b.u64(s.message_end_time);
  put_id_map(b, s.channel_message_counts);
  b.end_record(r);
}

void put_metadata(Builder& b, const Metadata& m) {
  const size_t r = b.begin_record(Op::metadata);
  b.string(m.name);
  b.string_map(m.values);
  b.end_record(r);
}

void put_metadata_index(Builder& b, const MetadataIndex& m) {
  const size_t r = b.begin_record(Op::metadata_index);
  b.u64(m.offset);
  b.u64(m.length);
  b.string(m.name);
  b.end_record(r);
}

void put_summary_offset(Builder& b, const SummaryOffset& s) {
  const size_t r = b.begin_record(Op::summary_offset);
  b.u8(s.group_opcode);
  b.u64(s.group_start);
  b.u64(s.group_length);
  b.end_record(r);
}

void put_data_end(Builder& b, uint32_t data_section_crc) {
  const size_t r = b.begin_record(Op::data_end);
  b.u32(data_section_crc);
  b.end_record(r);
}

Header parse_header(ByteSpan content) {
  Cursor c(content);
  Header h;
  h.profile = c.string("header profile");
  h.library = c.string("header library");
  return h;
}

Footer parse_footer(ByteSpan content) {
  if (content.size() != kFooterContent) {
    throw Malformed("footer of " + std::to_string(content.size()) + " bytes (a footer has 20)");
  }
  Cursor c(content);
  Footer f;
  f.summary_start = c.u64("footer summary_start");
  f.summary_offset_start = c.u64("footer summary_offset_start");
  f.summary_crc = c.u32("footer summary_crc");
  return f;
}

Schema parse_schema(ByteSpan content) {
  Cursor c(content);
  Schema s;
  s.id = c.u16("schema id");
  s.name = c.string("schema name");
  s.encoding = c.string("schema encoding");
  const ByteSpan data = c.bytes32("schema data");
  s.data.assign(data.begin(), data.end());
  return s;
}

Channel parse_channel(ByteSpan content) {
  Cursor c(content);
  Channel ch;
  ch.id = c.u16("channel id");
  ch.schema_id = c.u16("channel schema_id");
  ch.topic = c.string("channel topic");
  ch.message_encoding = c.string("channel message_encoding");
  ch.metadata = c.string_map("channel metadata");
  return ch;
}

MessageRef parse_message(ByteSpan content) {
  Cursor c(content);
  MessageRef m;
  m.channel_id = c.u16("message channel_id");
  m.sequence = c.u32("message sequence");
  m.log_time = c.u64("message log_time");
  m.publish_time = c.u64("message publish_time");
  m.data = c.rest();
  return m;
}

ChunkRecord parse_chunk(ByteSpan content) {
  Cursor c(content);
  ChunkRecord ch;
  ch.message_start_time = c.u64("chunk message_start_time");
  ch.message_end_time = c.u64("chunk message_end_time");
  ch.uncompressed_size = c.u64("chunk uncompressed_size");
  ch.uncompressed_crc = c.u32("chunk uncompressed_crc");
  ch.compression = c.string("chunk compression");
  ch.records = c.bytes64("chunk records");
  return ch;
}

ChunkIndex parse_chunk_index(ByteSpan content) {
  Cursor c(content);
  ChunkIndex ci;
  ci.message_start_time = c.u64("chunk index message_start_time");
  ci.message_end_time = c.u64("chunk index message_end_time");
  ci.chunk_start_offset = c.u64("chunk index chunk_start_offset");
  ci.chunk_length = c.u64("chunk index chunk_length");
  ci.message_index_offsets = id_map(c, "chunk index message_index_offsets");
  ci.message_index_length = c.u64("chunk index message_index_length");
  ci.compression = c.string("chunk index compression");
  ci.compressed_size = c.u64("chunk index compressed_size");
  ci.uncompressed_size = c.u64("chunk index uncompressed_size");
  return ci;
}

Statistics parse_statistics(ByteSpan content) {
  Cursor c(content);
  Statistics s;
  s.message_count = c.u64("statistics message_count");
  s.schema_count = c.u16("statistics schema_count");
  s.channel_count = c.u32("statistics channel_count");
  s.attachment_count = c.u32("statistics attachment_count");
  s.metadata_count = c.u32("statistics metadata_count");
  s.chunk_count = c.u32("statistics chunk_count");
  s.message_start_time = c.u64("statistics message_start_time");
  s.message_end_time = c.u64("statistics message_end_time");
  s.channel_message_counts = id_map(c, "statistics channel_message_counts");
  return s;
}

Metadata parse_metadata(ByteSpan content) {
  Cursor c(content);
  Metadata m;
  m.name = c.string("metadata name");
  m.values = c.string_map("metadata values");
  return m;
}

MetadataIndex parse_metadata_index(ByteSpan content) {
  Cursor c(content);
  MetadataIndex m;
  m.offset = c.u64("metadata index offset");
  m.length = c.u64("metadata index length");
  m.name = c.string("metadata index name");
  return m;
}

Message to_message(const MessageRef& m) {
  Message out;
  out.channel_id = m.channel_id;
  out.sequence = m.sequence;
  out.log_time = m.log_time;
  out.publish_time = m.publish_time;
  out.data.assign(m.data.begin(), m.data.end());
  return out;
}

}  // namespace mcap::detail
