#include "base64.hpp"

#include <array>

namespace msk::io::meshio {

namespace {

constexpr char alphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
constexpr uint8_t invalid = 0xff;
constexpr uint8_t blank = 0xfe;
constexpr uint8_t pad = 0xfd;

constexpr std::array<uint8_t, 256> make_table() {
  std::array<uint8_t, 256> t{};
  for (auto& v : t) v = invalid;
  for (uint8_t i = 0; i < 64; ++i) t[static_cast<unsigned char>(alphabet[i])] = i;
  for (const char c : {' ', '\t', '\n', '\r', '\f', '\v'}) t[static_cast<unsigned char>(c)] = blank;
  t['='] = pad;
  return t;
}
constexpr std::array<uint8_t, 256> table = make_table();

}  // namespace

void base64_decode(std::string_view text, std::vector<std::byte>& out) {
  out.reserve(out.size() + text.size() / 4 * 3 + 3);
  uint32_t acc = 0;
  int have = 0;     // sextets in acc
  int padding = 0;  // '=' seen in the current group
  for (std::size_t i = 0; i < text.size(); ++i) {
    const uint8_t v = table[static_cast<unsigned char>(text[i])];
    if (v == blank) continue;
    if (v == invalid)
      throw Base64Error(i,
                        "invalid base64 character (code " + std::to_string(static_cast<unsigned char>(text[i])) + ")");
    if (v == pad) {
      if (have < 2 || have + padding >= 4) throw Base64Error(i, "misplaced base64 padding '='");
      ++padding;
      if (have + padding == 4) {
        // Group complete: 2 sextets → 1 byte, 3 sextets → 2 bytes.
        if (have == 2) {
          out.push_back(static_cast<std::byte>(acc >> 4));
        } else {
          out.push_back(static_cast<std::byte>(acc >> 10));
          out.push_back(static_cast<std::byte>(acc >> 2));
        }
        acc = 0;
        have = 0;
        padding = 0;
      }
      continue;
    }
    if (padding != 0) throw Base64Error(i, "base64 data inside a padded group");
    acc = (acc << 6) | v;
    if (++have == 4) {
      out.push_back(static_cast<std::byte>(acc >> 16));
      out.push_back(static_cast<std::byte>(acc >> 8));
      out.push_back(static_cast<std::byte>(acc));
      acc = 0;
      have = 0;
    }
  }
  if (padding != 0) throw Base64Error(text.size(), "incomplete base64 padding");
  if (have == 1) throw Base64Error(text.size(), "dangling base64 character at the end");
  if (have == 2) out.push_back(static_cast<std::byte>(acc >> 4));
  if (have == 3) {
    out.push_back(static_cast<std::byte>(acc >> 10));
    out.push_back(static_cast<std::byte>(acc >> 2));
  }
}

void base64_encode(std::span<const std::byte> bytes, std::string& out) {
  out.reserve(out.size() + (bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  const auto at = [&](std::size_t k) { return static_cast<uint32_t>(bytes[k]); };
  for (; i + 3 <= bytes.size(); i += 3) {
    const uint32_t v = (at(i) << 16) | (at(i + 1) << 8) | at(i + 2);
    out += alphabet[(v >> 18) & 63];
    out += alphabet[(v >> 12) & 63];
    out += alphabet[(v >> 6) & 63];
    out += alphabet[v & 63];
  }
  const std::size_t rest = bytes.size() - i;
  if (rest == 0) return;
  const uint32_t v = (at(i) << 16) | (rest == 2 ? at(i + 1) << 8 : 0);
  out += alphabet[(v >> 18) & 63];
  out += alphabet[(v >> 12) & 63];
  out += rest == 2 ? alphabet[(v >> 6) & 63] : '=';
  out += '=';
}

}  // namespace msk::io::meshio
