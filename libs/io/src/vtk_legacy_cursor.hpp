#pragma once
// A bounds-checked cursor over the bytes of a legacy VTK file: header tokens and lines, ASCII
// and big-endian binary values, and errors that name the file and the line (ASCII) or byte
// offset (BINARY data). Private to vtk_legacy_*.cpp.
#include <io/error.hpp>

#include <bit>
#include <charconv>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace msk::io::vtk_detail {

/// The numeric value types of the format.
enum class Scalar { u8, i8, u16, i16, u32, i32, u64, i64, f32, f64 };

/// Bytes per value in BINARY files.
size_t scalar_size(Scalar s) noexcept;
/// The value type a type name denotes (case-insensitive), or nullopt (also for bit and string).
std::optional<Scalar> scalar_from_name(std::string_view name) noexcept;

/// Case-insensitive ASCII equality.
bool iequals(std::string_view a, std::string_view b) noexcept;

class Cursor {
 public:
  Cursor(std::span<const std::byte> bytes, std::string name) : bytes_(bytes), name_(std::move(name)) {}

  /// After BINARY: errors report byte offsets instead of lines.
  void set_binary(bool binary) noexcept { binary_ = binary; }
  bool binary() const noexcept { return binary_; }
  size_t offset() const noexcept { return pos_; }
  size_t remaining() const noexcept { return bytes_.size() - pos_; }
  const std::string& name() const noexcept { return name_; }

  /// Throws ParseError at byte `at` (reported as its line for ASCII files).
  [[noreturn]] void fail(size_t at, const std::string& reason) const;
  [[noreturn]] void fail(const std::string& reason) const { fail(pos_, reason); }

  /// The rest of the current line without its "\n" (and "\r"), moving past the newline;
  /// nullopt at the end of the data.
  std::optional<std::string_view> line();
  /// The next whitespace-separated token, or nullopt at the end of the data.
  std::optional<std::string_view> token();
  /// The next token without consuming it.
  std::optional<std::string_view> peek_token();
  /// The next token on the current line only (spaces, tabs and "\r" skipped), or nullopt if
  /// the line ends first; the newline is not consumed.
  std::optional<std::string_view> token_on_line();
  /// The next token; throws "expected <what>" at the end of the data.
  std::string_view expect_token(std::string_view what);
  /// The next token as a count (a non-negative integer); throws otherwise.
  uint64_t expect_count(std::string_view what);
  /// Before BINARY data: skips the rest of the header line, which must be blank.
  void end_header_line();
  /// Throws unless `count` values of `type` can still be in the data (binary: exact bytes;
  /// ASCII: one digit and one separator each). Call before allocating for them.
  void require_room(uint64_t count, Scalar type, std::string_view what) const;

  /// Reads one value as double (ASCII token or big-endian binary); `at` gets its byte offset.
  double real(Scalar type, size_t& at);
  /// Reads one value as an integer; floating types and fractional tokens are errors.
  int64_t integer(Scalar type, size_t& at);

  /// A token for an error message: printable ASCII only, at most 40 characters.
  static std::string quoted(std::string_view token);

 private:
  bool is_space(size_t i) const noexcept;
  template <class T>
  T load() noexcept {
    T value;
    unsigned char raw[sizeof(T)];
    std::memcpy(raw, bytes_.data() + pos_, sizeof(T));
    if constexpr (std::endian::native == std::endian::little)
      for (size_t i = 0; i < sizeof(T) / 2; ++i) std::swap(raw[i], raw[sizeof(T) - 1 - i]);
    std::memcpy(&value, raw, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  void need_binary(Scalar type);

  std::span<const std::byte> bytes_;
  std::string name_;
  size_t pos_ = 0;
  bool binary_ = false;
};

}  // namespace msk::io::vtk_detail
