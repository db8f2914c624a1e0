#pragma once
// Byte-level helpers of the mesh readers and writers: whole-file reads, output sinks, loads
// in either byte order, a bounds-checked byte cursor and overflow-checked size arithmetic.
#include <io/error.hpp>

#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace msk::io::meshio {

using Bytes = std::span<const std::byte>;

/// The whole file. Throws IoError naming the file and the system's reason.
std::vector<std::byte> read_file_bytes(const std::filesystem::path& path);

/// A whole file in memory: mapped read-only when it is a regular file of at least 1 MiB
/// (saving the copy, and the page faults of a fresh buffer, on large meshes), read into a
/// buffer otherwise. Throws IoError naming the file and the system's reason. A mapped file
/// truncated by another process while it is read raises SIGBUS, as any mapped file would.
class FileBytes {
 public:
  explicit FileBytes(const std::filesystem::path& path);
  ~FileBytes();
  FileBytes(const FileBytes&) = delete;
  FileBytes& operator=(const FileBytes&) = delete;
  std::span<const std::byte> bytes() const noexcept { return view_; }

 private:
  std::vector<std::byte> buffer_;
  void* map_ = nullptr;
  std::size_t map_size_ = 0;
  std::span<const std::byte> view_;
};

/// The bytes viewed as characters.
inline std::string_view as_chars(Bytes bytes) { return {reinterpret_cast<const char*>(bytes.data()), bytes.size()}; }

/// Throws std::invalid_argument unless `unit` (metres per file unit) is finite and > 0.
void check_length_unit(double unit, const char* where);

/// `v` rounded to float; beyond float's range ±infinity (a plain cast would be undefined).
inline float narrow_float(double v) {
  constexpr double max = std::numeric_limits<float>::max();
  if (v > max) return std::numeric_limits<float>::infinity();
  if (v < -max) return -std::numeric_limits<float>::infinity();
  return static_cast<float>(v);  // NaN stays NaN
}

/// a * b, or false when it overflows.
inline bool checked_mul(uint64_t a, uint64_t b, uint64_t& out) { return !__builtin_mul_overflow(a, b, &out); }
/// a + b, or false when it overflows.
inline bool checked_add(uint64_t a, uint64_t b, uint64_t& out) { return !__builtin_add_overflow(a, b, &out); }

/// Reverses the bytes of an unsigned integer.
template <class U>
U swap_bytes(U v) {
  U out = 0;
  for (std::size_t i = 0; i < sizeof(U); ++i) {
    out = static_cast<U>((out << 8) | (v & 0xffU));
    v = static_cast<U>(v >> 8);
  }
  return out;
}

template <std::size_t N>
struct UintOfSize;
template <>
struct UintOfSize<1> {
  using type = uint8_t;
};
template <>
struct UintOfSize<2> {
  using type = uint16_t;
};
template <>
struct UintOfSize<4> {
  using type = uint32_t;
};
template <>
struct UintOfSize<8> {
  using type = uint64_t;
};

/// The T stored at p in the given byte order (p need not be aligned).
template <class T>
T load(const std::byte* p, bool big_endian) {
  using U = typename UintOfSize<sizeof(T)>::type;
  U u;
  std::memcpy(&u, p, sizeof u);
  if (big_endian != (std::endian::native == std::endian::big)) u = swap_bytes(u);
  T v;
  std::memcpy(&v, &u, sizeof v);
  return v;
}

/// Destination of a writer's bytes.
class ByteSink {
 public:
  virtual ~ByteSink() = default;
  virtual void write(const void* data, std::size_t n) = 0;
  void write(std::string_view s) { write(s.data(), s.size()); }
};

/// Appends to a vector.
class VectorSink final : public ByteSink {
 public:
  explicit VectorSink(std::vector<std::byte>& out) : out_(out) {}
  void write(const void* data, std::size_t n) override;

 private:
  std::vector<std::byte>& out_;
};

/// Writes to a file; close() reports any error as IoError naming the file.
class FileSink final : public ByteSink {
 public:
  explicit FileSink(const std::filesystem::path& path);
  ~FileSink() override;
  FileSink(const FileSink&) = delete;
  FileSink& operator=(const FileSink&) = delete;
  void write(const void* data, std::size_t n) override;
  /// Flushes and closes; throws IoError when anything failed.
  void close();

 private:
  std::filesystem::path path_;
  std::FILE* file_ = nullptr;
};

/// Writes `bytes` to `path` (IoError on failure).
void write_file_bytes(const std::filesystem::path& path, Bytes bytes);

/// Reads fixed-size values from a byte span, failing with ParseError at the byte offset
/// when the data runs out.
class ByteCursor {
 public:
  ByteCursor(Bytes data, std::string file, bool big_endian, std::size_t pos = 0)
      : data_(data), file_(std::move(file)), big_endian_(big_endian), pos_(pos) {}

  std::size_t pos() const noexcept { return pos_; }
  std::size_t remaining() const noexcept { return data_.size() - pos_; }
  const std::string& file() const noexcept { return file_; }
  bool big_endian() const noexcept { return big_endian_; }

  /// Throws ParseError unless n more bytes are present.
  void need(std::size_t n, std::string_view what) const;
  /// The next n bytes (checked), advancing past them.
  const std::byte* take(std::size_t n, std::string_view what) {
    need(n, what);
    const std::byte* p = data_.data() + pos_;
    pos_ += n;
    return p;
  }
  template <class T>
  T read(std::string_view what) {
    return load<T>(take(sizeof(T), what), big_endian_);
  }
  [[noreturn]] void fail(const std::string& reason) const { fail_at(pos_, reason); }
  [[noreturn]] void fail_at(std::size_t pos, const std::string& reason) const {
    throw ParseError(file_, Position::byte_offset, pos, reason);
  }

 private:
  Bytes data_;
  std::string file_;
  bool big_endian_;
  std::size_t pos_;
};

}  // namespace msk::io::meshio
