#pragma once
// Base64 (RFC 4648 alphabet) as VTK XML files use it. The decoder accepts concatenated
// padded streams ("AAAA==BBBB…"), because VTK encodes a binary header and its data
// separately, skips whitespace, and accepts an unpadded final group of 2 or 3 characters.
#include <cstddef>
#include <cstdint>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace msk::io::meshio {

/// A malformed base64 text; `offset` is the character offset in the decoded text.
class Base64Error : public std::runtime_error {
 public:
  Base64Error(std::size_t offset, const std::string& reason) : std::runtime_error(reason), offset(offset) {}
  std::size_t offset;
};

/// Appends the bytes `text` encodes to `out`. Throws Base64Error for an invalid character, a
/// misplaced '=' or a dangling single character.
void base64_decode(std::string_view text, std::vector<std::byte>& out);

/// Appends the padded encoding of `bytes` to `out`.
void base64_encode(std::span<const std::byte> bytes, std::string& out);

}  // namespace msk::io::meshio
