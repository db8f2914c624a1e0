#pragma once
/// \file The bridge's binary WebSocket messages (PROTOCOL.md): the magic `MSKV`, a version, a
/// JSON header and an array area of raw little-endian arrays on 4-byte boundaries that the
/// header refers to by offset. MessageBuilder writes them, parse_message() reads them back
/// (tests, the bench, the fuzzer).
#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

namespace msk::viewer {

inline constexpr uint32_t protocol_version = 1;

/// The element type of an array in a message.
enum class ArrayType : uint8_t { f32, u32, u8 };

/// The protocol's name of `type` ("f32", "u32", "u8").
const char* to_string(ArrayType type) noexcept;

/// An array to be placed in a message: its raw little-endian bytes and element type.
struct Array {
  ArrayType type = ArrayType::f32;
  size_t count = 0;
  std::vector<std::byte> bytes;  ///< count elements, little-endian
};

/// An array of floats (doubles are narrowed to float: the page draws in single precision).
Array float_array(std::span<const float> values);
/// \copydoc float_array
Array float_array(std::span<const double> values);
/// An array of 32-bit indices.
Array index_array(std::span<const uint32_t> values);
/// An array of bytes, one per flag (1 true, 0 false).
Array flag_array(const std::vector<bool>& values);

/// Thrown by parse_message() for bytes that are not a well-formed message.
class MessageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Collects arrays, then writes the message around a header that refers to them.
class MessageBuilder {
 public:
  /// Reserves room for `array` (which must outlive the builder) in the array area; returns a
  /// stand-in to put in the header, which finish() replaces by the reference
  /// `{"offset", "count", "type"}`.
  nlohmann::json add(const Array& array);
  /// The whole message: magic, version, `header` (dumped, padded to a multiple of 4) and the
  /// arrays added, in order. Call once; the builder is spent.
  std::string finish(const nlohmann::json& header);

 private:
  std::vector<const Array*> arrays_;
  std::vector<size_t> offsets_;  ///< from the start of the array area
  size_t area_size_ = 0;
};

/// A message read back: its header and its raw bytes (for the arrays).
struct ParsedMessage {
  nlohmann::json header;
  std::span<const std::byte> bytes;

  /// The floats of the array `ref` (a header reference of type f32).
  /// \throws MessageError when the reference is malformed, not f32, or outside the message.
  std::vector<float> floats(const nlohmann::json& ref) const;
  /// The 32-bit values of the array `ref` (type u32). \throws MessageError as floats().
  std::vector<uint32_t> indices(const nlohmann::json& ref) const;
  /// The bytes of the array `ref` (type u8). \throws MessageError as floats().
  std::vector<uint8_t> flags(const nlohmann::json& ref) const;
};

/// Parses a message. The result refers to `bytes`, which must outlive it.
/// \throws MessageError naming the byte offset of the first thing wrong (magic, version,
///   header length, JSON).
ParsedMessage parse_message(std::span<const std::byte> bytes);

}  // namespace msk::viewer
