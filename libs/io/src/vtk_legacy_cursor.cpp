#include "vtk_legacy_cursor.hpp"

#include <algorithm>
#include <array>
#include <limits>
#include <utility>

namespace msk::io::vtk_detail {

size_t scalar_size(Scalar s) noexcept {
  switch (s) {
    case Scalar::u8:
    case Scalar::i8:
      return 1;
    case Scalar::u16:
    case Scalar::i16:
      return 2;
    case Scalar::u32:
    case Scalar::i32:
    case Scalar::f32:
      return 4;
    case Scalar::u64:
    case Scalar::i64:
    case Scalar::f64:
      return 8;
  }
  return 8;
}

bool iequals(std::string_view a, std::string_view b) noexcept {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           const auto lower = [](char c) { return c >= 'A' && c <= 'Z' ? static_cast<char>(c - 'A' + 'a') : c; };
           return lower(x) == lower(y);
         });
}

std::optional<Scalar> scalar_from_name(std::string_view name) noexcept {
  // "long" is 64-bit as VTK writes it on LP64 systems; vtkIdType arrays are written as 32-bit int.
  static constexpr std::array<std::pair<std::string_view, Scalar>, 20> names{{
      {"unsigned_char", Scalar::u8},  {"char", Scalar::i8},           {"unsigned_short", Scalar::u16},
      {"short", Scalar::i16},         {"unsigned_int", Scalar::u32},  {"int", Scalar::i32},
      {"unsigned_long", Scalar::u64}, {"long", Scalar::i64},          {"float", Scalar::f32},
      {"double", Scalar::f64},        {"vtkIdType", Scalar::i32},     {"vtktypeint8", Scalar::i8},
      {"vtktypeuint8", Scalar::u8},   {"vtktypeint16", Scalar::i16},  {"vtktypeuint16", Scalar::u16},
      {"vtktypeint32", Scalar::i32},  {"vtktypeuint32", Scalar::u32}, {"vtktypeint64", Scalar::i64},
      {"vtktypeuint64", Scalar::u64}, {"signed_char", Scalar::i8},
  }};
  for (const auto& [n, s] : names)
    if (iequals(n, name)) return s;
  return std::nullopt;
}

std::string Cursor::quoted(std::string_view token) {
  std::string out = "'";
  for (char c : token.substr(0, 40)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  if (token.size() > 40) out += "...";
  return out + "'";
}

void Cursor::fail(size_t at, const std::string& reason) const {
  at = std::min(at, bytes_.size());
  if (binary_) throw ParseError(name_, Position::byte_offset, at, reason);
  const auto* begin = reinterpret_cast<const char*>(bytes_.data());
  const uint64_t line = 1 + static_cast<uint64_t>(std::count(begin, begin + at, '\n'));
  throw ParseError(name_, Position::line, line, reason);
}

bool Cursor::is_space(size_t i) const noexcept {
  const auto c = static_cast<char>(bytes_[i]);
  return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

std::optional<std::string_view> Cursor::line() {
  if (pos_ >= bytes_.size()) return std::nullopt;
  const auto* begin = reinterpret_cast<const char*>(bytes_.data()) + pos_;
  const auto* end = reinterpret_cast<const char*>(bytes_.data()) + bytes_.size();
  const auto* newline = std::find(begin, end, '\n');
  std::string_view text(begin, static_cast<size_t>(newline - begin));
  pos_ += text.size() + (newline != end ? 1 : 0);
  if (!text.empty() && text.back() == '\r') text.remove_suffix(1);
  return text;
}

std::optional<std::string_view> Cursor::token() {
  while (pos_ < bytes_.size() && is_space(pos_)) ++pos_;
  if (pos_ >= bytes_.size()) return std::nullopt;
  const size_t begin = pos_;
  while (pos_ < bytes_.size() && !is_space(pos_)) ++pos_;
  return std::string_view(reinterpret_cast<const char*>(bytes_.data()) + begin, pos_ - begin);
}

std::optional<std::string_view> Cursor::peek_token() {
  const size_t saved = pos_;
  auto t = token();
  pos_ = saved;
  return t;
}

std::optional<std::string_view> Cursor::token_on_line() {
  size_t p = pos_;
  while (p < bytes_.size() &&
         (bytes_[p] == std::byte{' '} || bytes_[p] == std::byte{'\t'} || bytes_[p] == std::byte{'\r'}))
    ++p;
  if (p >= bytes_.size() || bytes_[p] == std::byte{'\n'}) return std::nullopt;
  pos_ = p;
  return token();
}

std::string_view Cursor::expect_token(std::string_view what) {
  const auto t = token();
  if (!t) fail("expected " + std::string(what) + ", found the end of the file");
  return *t;
}

uint64_t Cursor::expect_count(std::string_view what) {
  const std::string_view t = expect_token(what);
  uint64_t value = 0;
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), value);
  if (ec != std::errc() || end != t.data() + t.size())
    fail(pos_ - t.size(), "expected " + std::string(what) + " (a non-negative integer), found " + quoted(t));
  return value;
}

void Cursor::end_header_line() {
  while (pos_ < bytes_.size() &&
         (bytes_[pos_] == std::byte{' '} || bytes_[pos_] == std::byte{'\t'} || bytes_[pos_] == std::byte{'\r'}))
    ++pos_;
  if (pos_ >= bytes_.size()) return;  // the data check that follows reports the truncation
  if (bytes_[pos_] != std::byte{'\n'}) {
    // Other whitespace (\v, \f) before the end of the header line leaves no token to quote.
    const auto token = peek_token();
    fail(token ? "unexpected text before binary data: " + quoted(*token) : "unexpected whitespace before binary data");
  }
  ++pos_;
}

void Cursor::require_room(uint64_t count, Scalar type, std::string_view what) const {
  const uint64_t left = remaining();
  const bool fits = binary_ ? count <= left / scalar_size(type) : count <= left / 2 + 1;
  if (!fits)
    fail(std::string(what) + ": " + std::to_string(count) + " values announced but only " + std::to_string(left) +
         " bytes are left");
}

void Cursor::need_binary(Scalar type) {
  if (remaining() < scalar_size(type))
    fail("truncated: a " + std::to_string(scalar_size(type)) + "-byte value needs more than the " +
         std::to_string(remaining()) + " bytes left");
}

double Cursor::real(Scalar type, size_t& at) {
  if (!binary_) {
    const auto t = token();
    at = pos_ - (t ? t->size() : 0);
    if (!t) fail("truncated: expected a number, found the end of the file");
    std::string_view s = *t;
    if (s.size() > 1 && s[0] == '+') s.remove_prefix(1);
    // float data are parsed as float, as VTK stores them (so float text round-trips exactly).
    std::from_chars_result r{};
    double value = 0;
    if (type == Scalar::f32) {
      float f = 0;
      r = std::from_chars(s.data(), s.data() + s.size(), f);
      value = f;
    } else {
      r = std::from_chars(s.data(), s.data() + s.size(), value);
    }
    if (r.ec == std::errc::result_out_of_range) fail(at, "number out of range: " + quoted(*t));
    if (r.ec != std::errc() || r.ptr != s.data() + s.size()) fail(at, "expected a number, found " + quoted(*t));
    return value;
  }
  need_binary(type);
  at = pos_;
  switch (type) {
    case Scalar::f32:
      return static_cast<double>(std::bit_cast<float>(load<uint32_t>()));
    case Scalar::f64:
      return std::bit_cast<double>(load<uint64_t>());
    case Scalar::u64:
      return static_cast<double>(load<uint64_t>());
    default:
      return static_cast<double>(integer(type, at));
  }
}

int64_t Cursor::integer(Scalar type, size_t& at) {
  if (!binary_) {
    const auto t = token();
    at = pos_ - (t ? t->size() : 0);
    if (!t) fail("truncated: expected an integer, found the end of the file");
    std::string_view s = *t;
    if (s.size() > 1 && s[0] == '+') s.remove_prefix(1);
    int64_t value = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    if (ec != std::errc() || end != s.data() + s.size()) fail(at, "expected an integer, found " + quoted(*t));
    return value;
  }
  need_binary(type);
  at = pos_;
  switch (type) {
    case Scalar::u8:
      return load<uint8_t>();
    case Scalar::i8:
      return load<int8_t>();
    case Scalar::u16:
      return load<uint16_t>();
    case Scalar::i16:
      return load<int16_t>();
    case Scalar::u32:
      return load<uint32_t>();
    case Scalar::i32:
      return load<int32_t>();
    case Scalar::i64:
      return load<int64_t>();
    case Scalar::u64: {
      const uint64_t v = load<uint64_t>();
      if (v > static_cast<uint64_t>(std::numeric_limits<int64_t>::max())) fail(at, "unsigned value out of range");
      return static_cast<int64_t>(v);
    }
    case Scalar::f32:
    case Scalar::f64:
      break;
  }
  fail(at, "expected an integer type, the data are floating point");
}

}  // namespace msk::io::vtk_detail
