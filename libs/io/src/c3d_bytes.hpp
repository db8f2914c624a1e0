#pragma once
/// \file Private: bounds-checked access to the bytes of a C3D file in its processor's number
/// format, and the parameter-section parser shared by the C3D reader.
#include <io/c3d.hpp>
#include <io/error.hpp>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace msk::io::c3d_detail {

/// IEEE single from its bit pattern.
inline float float_from_bits(uint32_t bits) {
  float f = 0.0F;
  std::memcpy(&f, &bits, sizeof f);
  return f;
}

/// DEC (VAX) F_floating from the four bytes as stored: two little-endian 16-bit words, the
/// first holding sign, 8-bit exponent (bias 128) and the top 7 fraction bits; value =
/// 0.1fff… × 2^(e−128). Exponent 0 is zero (or, with the sign set, the reserved operand: NaN).
inline double vax_to_double(const uint8_t* b) {
  const uint32_t w0 = static_cast<uint32_t>(b[0]) | (static_cast<uint32_t>(b[1]) << 8);
  const uint32_t w1 = static_cast<uint32_t>(b[2]) | (static_cast<uint32_t>(b[3]) << 8);
  const bool negative = (w0 & 0x8000U) != 0;
  const int exponent = static_cast<int>((w0 >> 7) & 0xFFU);
  if (exponent == 0) return negative ? std::nan("") : 0.0;
  const uint32_t mantissa = 0x800000U | ((w0 & 0x7FU) << 16) | w1;  // 24 bits, hidden bit set
  const double v = std::ldexp(static_cast<double>(mantissa), exponent - 128 - 24);
  return negative ? -v : v;
}

/// The bytes of one C3D file with its number format; every access is bounds-checked and a
/// failure is a ParseError naming the file and the offset.
class Bytes {
 public:
  Bytes(std::span<const uint8_t> data, const std::string& file) : data_(data), file_(file) {}

  uint64_t size() const noexcept { return data_.size(); }
  const std::string& file() const noexcept { return file_; }
  C3dProcessor processor() const noexcept { return processor_; }
  void set_processor(C3dProcessor p) noexcept { processor_ = p; }

  [[noreturn]] void fail(uint64_t offset, const std::string& reason) const {
    throw ParseError(file_, Position::byte_offset, offset, reason);
  }
  /// Throws unless [offset, offset + n) lies inside the file.
  void need(uint64_t offset, uint64_t n, const char* what) const {
    if (offset > size() || n > size() - offset)
      fail(offset, std::string("truncated: ") + what + " needs " + std::to_string(n) + " bytes, file ends at byte " +
                       std::to_string(size()));
  }
  const uint8_t* at(uint64_t offset, uint64_t n, const char* what) const {
    need(offset, n, what);
    return data_.data() + offset;
  }
  uint8_t u8(uint64_t offset, const char* what) const { return *at(offset, 1, what); }
  int8_t i8(uint64_t offset, const char* what) const { return static_cast<int8_t>(u8(offset, what)); }
  uint16_t u16(uint64_t offset, const char* what) const {
    const uint8_t* b = at(offset, 2, what);
    return processor_ == C3dProcessor::mips ? static_cast<uint16_t>((b[0] << 8) | b[1])
                                            : static_cast<uint16_t>(b[0] | (b[1] << 8));
  }
  int16_t i16(uint64_t offset, const char* what) const { return static_cast<int16_t>(u16(offset, what)); }
  double f32(uint64_t offset, const char* what) const { return decode_f32(at(offset, 4, what)); }

  /// Unchecked decoders for the data loop (the caller has checked the whole frame range).
  int16_t decode_i16(const uint8_t* b) const noexcept {
    return static_cast<int16_t>(processor_ == C3dProcessor::mips ? ((b[0] << 8) | b[1]) : (b[0] | (b[1] << 8)));
  }
  double decode_f32(const uint8_t* b) const noexcept {
    if (processor_ == C3dProcessor::dec) return vax_to_double(b);
    uint32_t bits = 0;
    if (processor_ == C3dProcessor::mips)
      bits = (uint32_t{b[0]} << 24) | (uint32_t{b[1]} << 16) | (uint32_t{b[2]} << 8) | uint32_t{b[3]};
    else
      bits = uint32_t{b[0]} | (uint32_t{b[1]} << 8) | (uint32_t{b[2]} << 16) | (uint32_t{b[3]} << 24);
    return static_cast<double>(float_from_bits(bits));
  }

 private:
  std::span<const uint8_t> data_;
  const std::string& file_;
  C3dProcessor processor_ = C3dProcessor::intel;
};

/// Decodes every group and parameter record in [start + 4, end) (start = first byte of the
/// parameter section). Keys are "GROUP:NAME", upper case. Throws ParseError on records or
/// next-record offsets outside the section, unknown element types or too many dimensions.
std::map<std::string, C3dParameter> parse_parameters(const Bytes& bytes, uint64_t start, uint64_t end,
                                                     std::vector<std::string>& warnings);

/// "file:byte N: what" for a warnings list.
inline std::string warning_at(const Bytes& bytes, uint64_t offset, const std::string& what) {
  return bytes.file() + ":byte " + std::to_string(offset) + ": " + what;
}

}  // namespace msk::io::c3d_detail
