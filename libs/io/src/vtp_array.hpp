#pragma once
// Decoding one VTK XML DataArray: ascii text, inline base64 ("binary") or a slice of the
// appended section (raw or base64), each optionally zlib-compressed, in any numeric type and
// either byte order. Errors name the file and the array's line (inline) or byte (appended).
#include "mesh_bytes.hpp"

#include <tinyxml2.h>

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace msk::io::meshio {

enum class ScalarType : uint8_t { int8, uint8, int16, uint16, int32, uint32, int64, uint64, float32, float64 };

/// The type a DataArray's `type` attribute names (VTK XML spelling), or nothing.
std::optional<ScalarType> parse_scalar_type(std::string_view name);
std::size_t scalar_size(ScalarType t);
bool is_integer(ScalarType t);

/// What the VTKFile element and the appended section tell every array decoder.
struct VtpFile {
  enum class Compressor : uint8_t { none, zlib, unsupported };
  std::string name;
  bool big_endian = false;
  bool header64 = false;
  Compressor compressor = Compressor::none;
  std::string compressor_name;
  bool has_appended = false;
  bool appended_base64 = false;
  Bytes appended;                          // the bytes after the '_' marker
  uint64_t appended_file_offset = 0;       // byte offset of appended[0] in the file
  std::vector<uint64_t> appended_offsets;  // every appended array's offset, sorted, unique

  [[noreturn]] void fail_line(uint64_t line, const std::string& reason) const {
    throw ParseError(name, Position::line, line, reason);
  }
  [[noreturn]] void fail_at(const tinyxml2::XMLElement& el, const std::string& reason) const {
    fail_line(static_cast<uint64_t>(el.GetLineNum()), reason);
  }
};

/// The element's unsigned integer attribute, `fallback` when absent; fails (naming the
/// element's line) when it is present but not a non-negative integer.
uint64_t uint_attribute(const VtpFile& file, const tinyxml2::XMLElement& el, const char* attr, uint64_t fallback);

/// The array's declared scalar type; fails for a missing or unknown `type`.
ScalarType array_type(const VtpFile& file, const tinyxml2::XMLElement& el, std::string_view label);

/// One array's values, checked to number exactly `count` and held undecoded (binary) or
/// parsed (ascii), ready to be copied into their destination without further allocation.
class ArrayData {
 public:
  ArrayData() = default;
  ArrayData(ArrayData&&) = default;  // view_ may point into owned_, whose buffer moves along
  ArrayData& operator=(ArrayData&&) = default;
  ArrayData(const ArrayData&) = delete;
  ArrayData& operator=(const ArrayData&) = delete;
  ~ArrayData() = default;

  uint64_t size() const noexcept { return count_; }
  bool integer_typed() const noexcept { return is_integer(type_); }
  /// Writes size() values as doubles (any type).
  void to_reals(double* dst) const;
  /// Writes size() values of an integer-typed array (UInt64 beyond int64 saturates).
  void to_integers(int64_t* dst) const;
  /// Writes size() values of an integer-typed array as int32 while checking each lies in
  /// [0, bound); returns the position of the first that does not (its value in `bad`), or
  /// size() when all do.
  uint64_t to_indices(int32_t* dst, int64_t bound, int64_t& bad) const;

 private:
  friend ArrayData open_array(const VtpFile&, const tinyxml2::XMLElement&, uint64_t, const std::string&, bool);
  ScalarType type_ = ScalarType::float64;
  uint64_t count_ = 0;
  bool big_endian_ = false;
  std::vector<std::byte> owned_;  // decoded base64 or inflated data
  Bytes view_;                    // the values' bytes, in file byte order
  std::vector<double> ascii_reals_;
  std::vector<int64_t> ascii_integers_;
  bool ascii_ = false;
};

/// Opens the array `el` expecting exactly `count` values (ascii text, inline base64 or
/// appended, compressed or not). `label` names it in errors ("Points", "PointData 'n'").
/// With `integer_only`, float-typed arrays fail. Throws ParseError.
ArrayData open_array(const VtpFile& file, const tinyxml2::XMLElement& el, uint64_t count, const std::string& label,
                     bool integer_only);

/// Exactly `count` values of the array as doubles.
std::vector<double> decode_reals(const VtpFile& file, const tinyxml2::XMLElement& el, uint64_t count,
                                 const std::string& label);

/// Exactly `count` values of an integer-typed array.
std::vector<int64_t> decode_integers(const VtpFile& file, const tinyxml2::XMLElement& el, uint64_t count,
                                     const std::string& label);

}  // namespace msk::io::meshio
