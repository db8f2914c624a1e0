#pragma once
// The MCAP wire format: little-endian integers, uint32-prefixed strings and maps, records
// of <opcode u8><content length u64><content>. A Builder appends, a Cursor reads within
// bounds and throws Malformed (a reason without file or offset; the caller adds those).
#include <array>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace mcap::detail {

using Bytes = std::vector<std::byte>;
using ByteSpan = std::span<const std::byte>;

/// The leading and trailing magic: 0x89 "MCAP" '0' "\r\n".
inline constexpr std::array<std::byte, 8> kMagic = {std::byte{0x89}, std::byte{'M'}, std::byte{'C'},  std::byte{'A'},
                                                    std::byte{'P'},  std::byte{'0'}, std::byte{'\r'}, std::byte{'\n'}};
/// Opcode byte plus the uint64 content length.
inline constexpr uint64_t kRecordPrefix = 9;
/// A Footer record's content: summary_start, summary_offset_start, summary_crc.
inline constexpr uint64_t kFooterContent = 20;
/// Footer record plus trailing magic.
inline constexpr uint64_t kFooterAndMagic = kRecordPrefix + kFooterContent + kMagic.size();
/// The largest record (or decompressed chunk) read into memory.
inline constexpr uint64_t kMaxRecordBytes = uint64_t{1} << 30;

enum class Op : uint8_t {
  header = 0x01,
  footer = 0x02,
  schema = 0x03,
  channel = 0x04,
  message = 0x05,
  chunk = 0x06,
  message_index = 0x07,
  chunk_index = 0x08,
  attachment = 0x09,
  attachment_index = 0x0A,
  statistics = 0x0B,
  metadata = 0x0C,
  metadata_index = 0x0D,
  summary_offset = 0x0E,
  data_end = 0x0F,
};

/// A heap buffer whose bytes are not zero-filled on allocation (pages a hostile size claims
/// but the decompressor never writes are never touched).
struct Buffer {
  std::unique_ptr<std::byte[]> data;
  uint64_t size = 0;
  ByteSpan span() const noexcept { return {data.get(), static_cast<size_t>(size)}; }
  /// An uninitialised buffer of `size` bytes.
  static Buffer uninitialised(uint64_t size) {
    return {std::make_unique_for_overwrite<std::byte[]>(static_cast<size_t>(size > 0 ? size : 1)), size};
  }
};

/// A record name for error messages ("opcode 0x42" for unknown ones).
std::string op_name(uint8_t op);

/// Malformed content; the reason only (the caller knows the file and the offset).
class Malformed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Appends little-endian values to a byte buffer.
class Builder {
 public:
  Bytes& bytes() noexcept { return buf_; }
  const Bytes& bytes() const noexcept { return buf_; }
  size_t size() const noexcept { return buf_.size(); }
  void u8(uint8_t v) { buf_.push_back(std::byte{v}); }
  void u16(uint16_t v) { le(v, 2); }
  void u32(uint32_t v) { le(v, 4); }
  void u64(uint64_t v) { le(v, 8); }
  void raw(ByteSpan data) { buf_.insert(buf_.end(), data.begin(), data.end()); }
  void string(const std::string& s);
  void string_map(const std::map<std::string, std::string>& m);
  /// Starts a record; returns the handle end_record() takes.
  size_t begin_record(Op op);
  /// Patches the content length of the record begun at `handle`: what this builder holds
  /// after it, plus `trailing` bytes of the record that follow in the file, not here.
  void end_record(size_t handle, uint64_t trailing = 0);

 private:
  void le(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) buf_.push_back(std::byte(static_cast<uint8_t>(v >> (8 * i))));
  }
  Bytes buf_;
};

/// Reads little-endian values from a span; every read is bounds-checked.
class Cursor {
 public:
  explicit Cursor(ByteSpan data) : data_(data) {}
  size_t remaining() const noexcept { return data_.size() - pos_; }
  size_t position() const noexcept { return pos_; }
  uint8_t u8(const char* what) { return static_cast<uint8_t>(le(1, what)); }
  uint16_t u16(const char* what) { return static_cast<uint16_t>(le(2, what)); }
  uint32_t u32(const char* what) { return static_cast<uint32_t>(le(4, what)); }
  uint64_t u64(const char* what) { return le(8, what); }
  /// `n` raw bytes.
  ByteSpan take(uint64_t n, const char* what);
  /// Everything left.
  ByteSpan rest() { return take(remaining(), "rest"); }
  std::string string(const char* what);
  /// uint32-prefixed bytes.
  ByteSpan bytes32(const char* what) { return take(u32(what), what); }
  /// uint64-prefixed bytes.
  ByteSpan bytes64(const char* what) { return take(u64(what), what); }
  std::map<std::string, std::string> string_map(const char* what);

 private:
  uint64_t le(int n, const char* what);
  ByteSpan data_;
  size_t pos_ = 0;
};

/// Reads the 9-byte record prefix at `p` (which must hold at least 9 bytes).
inline void read_prefix(const std::byte* p, uint8_t& op, uint64_t& length) {
  op = static_cast<uint8_t>(p[0]);
  length = 0;
  for (int i = 0; i < 8; ++i) length |= uint64_t{static_cast<uint8_t>(p[1 + i])} << (8 * i);
}

inline ByteSpan as_bytes(const std::string& s) { return std::as_bytes(std::span(s.data(), s.size())); }

}  // namespace mcap::detail
