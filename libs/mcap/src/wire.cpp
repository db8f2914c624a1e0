#include "wire.hpp"

#include <cstdio>

namespace mcap::detail {

std::string op_name(uint8_t op) {
  switch (static_cast<Op>(op)) {
    case Op::header:
      return "Header";
    case Op::footer:
      return "Footer";
    case Op::schema:
      return "Schema";
    case Op::channel:
      return "Channel";
    case Op::message:
      return "Message";
    case Op::chunk:
      return "Chunk";
    case Op::message_index:
      return "Message Index";
    case Op::chunk_index:
      return "Chunk Index";
    case Op::attachment:
      return "Attachment";
    case Op::attachment_index:
      return "Attachment Index";
    case Op::statistics:
      return "Statistics";
    case Op::metadata:
      return "Metadata";
    case Op::metadata_index:
      return "Metadata Index";
    case Op::summary_offset:
      return "Summary Offset";
    case Op::data_end:
      return "Data End";
  }
  char text[32];
  std::snprintf(text, sizeof text, "opcode 0x%02x", op);
  return text;
}

void Builder::string(const std::string& s) {
  if (s.size() > UINT32_MAX) throw std::length_error("MCAP string longer than 4 GiB");
  u32(static_cast<uint32_t>(s.size()));
  raw(as_bytes(s));
}

void Builder::string_map(const std::map<std::string, std::string>& m) {
  const size_t at = buf_.size();
  u32(0);
  for (const auto& [key, value] : m) {
    string(key);
    string(value);
  }
  const uint64_t length = buf_.size() - at - 4;
  if (length > UINT32_MAX) throw std::length_error("MCAP map longer than 4 GiB");
  for (int i = 0; i < 4; ++i) buf_[at + i] = std::byte(static_cast<uint8_t>(length >> (8 * i)));
}

size_t Builder::begin_record(Op op) {
  const size_t at = buf_.size();
  u8(static_cast<uint8_t>(op));
  u64(0);
  return at;
}

void Builder::end_record(size_t handle, uint64_t trailing) {
  const uint64_t length = buf_.size() - handle - kRecordPrefix + trailing;
  for (int i = 0; i < 8; ++i) buf_[handle + 1 + i] = std::byte(static_cast<uint8_t>(length >> (8 * i)));
}

uint64_t Cursor::le(int n, const char* what) {
  if (remaining() < static_cast<size_t>(n)) {
    throw Malformed(std::string(what) + ": needs " + std::to_string(n) + " bytes, " + std::to_string(remaining()) +
                    " left in the record");
  }
  uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= uint64_t{static_cast<uint8_t>(data_[pos_ + i])} << (8 * i);
  pos_ += n;
  return v;
}

ByteSpan Cursor::take(uint64_t n, const char* what) {
  if (n > remaining()) {
    throw Malformed(std::string(what) + ": length " + std::to_string(n) + " exceeds the " +
                    std::to_string(remaining()) + " bytes left in the record");
  }
  const ByteSpan out = data_.subspan(pos_, n);
  pos_ += n;
  return out;
}

std::string Cursor::string(const char* what) {
  const ByteSpan b = bytes32(what);
  return std::string(reinterpret_cast<const char*>(b.data()), b.size());
}

std::map<std::string, std::string> Cursor::string_map(const char* what) {
  Cursor entries(bytes32(what));
  std::map<std::string, std::string> out;
  while (entries.remaining() > 0) {
    std::string key = entries.string(what);
    std::string value = entries.string(what);
    out.insert_or_assign(std::move(key), std::move(value));
  }
  return out;
}

}  // namespace mcap::detail
