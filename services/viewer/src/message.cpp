// Writing and reading the bridge's binary messages (PROTOCOL.md).
#include <viewer/message.hpp>

#include <bit>
#include <cstring>

namespace msk::viewer {

static_assert(std::endian::native == std::endian::little, "the array area is written in native byte order");

namespace {

constexpr char magic[4] = {'M', 'S', 'K', 'V'};
constexpr size_t prefix_size = 12;
/// The key of the stand-in MessageBuilder::add returns.
constexpr const char* stand_in_key = "@array";

size_t round_up4(size_t n) { return (n + 3) & ~size_t{3}; }

size_t element_size(ArrayType type) { return type == ArrayType::u8 ? 1 : 4; }

template <class T>
Array raw_array(ArrayType type, std::span<const T> values) {
  Array a{.type = type, .count = values.size(), .bytes = std::vector<std::byte>(values.size_bytes())};
  if (!values.empty()) std::memcpy(a.bytes.data(), values.data(), values.size_bytes());
  return a;
}

/// Replaces every stand-in in `node` by its reference, the array area starting at `base`.
void resolve(nlohmann::json& node, const std::vector<const Array*>& arrays, const std::vector<size_t>& offsets,
             size_t base) {
  if (node.is_object()) {
    if (const auto it = node.find(stand_in_key); it != node.end() && node.size() == 1) {
      const auto i = it->get<size_t>();
      node = {{"offset", base + offsets[i]}, {"count", arrays[i]->count}, {"type", to_string(arrays[i]->type)}};
      return;
    }
    for (auto& [key, value] : node.items()) resolve(value, arrays, offsets, base);
  } else if (node.is_array()) {
    for (auto& value : node) resolve(value, arrays, offsets, base);
  }
}

uint32_t read_u32(std::span<const std::byte> bytes, size_t at) {
  uint32_t v;
  std::memcpy(&v, bytes.data() + at, 4);
  return v;
}

}  // namespace

const char* to_string(ArrayType type) noexcept {
  switch (type) {
    case ArrayType::f32:
      return "f32";
    case ArrayType::u32:
      return "u32";
    case ArrayType::u8:
      return "u8";
  }
  return "?";
}

Array float_array(std::span<const float> values) { return raw_array(ArrayType::f32, values); }

Array float_array(std::span<const double> values) {
  std::vector<float> narrowed(values.begin(), values.end());
  return raw_array(ArrayType::f32, std::span<const float>(narrowed));
}

Array index_array(std::span<const uint32_t> values) { return raw_array(ArrayType::u32, values); }

Array flag_array(const std::vector<bool>& values) {
  Array a{.type = ArrayType::u8, .count = values.size(), .bytes = std::vector<std::byte>(values.size())};
  for (size_t i = 0; i < values.size(); ++i) a.bytes[i] = std::byte{values[i] ? uint8_t{1} : uint8_t{0}};
  return a;
}

nlohmann::json MessageBuilder::add(const Array& array) {
  arrays_.push_back(&array);
  offsets_.push_back(area_size_);
  area_size_ = round_up4(area_size_ + array.bytes.size());
  return {{stand_in_key, arrays_.size() - 1}};
}

std::string MessageBuilder::finish(const nlohmann::json& header) {
  // The offsets in the header depend on the header's length: grow the guess until the
  // header written with it fits (lengths only grow with the base, so this ends).
  size_t header_size = 0;
  std::string text;
  for (;;) {
    nlohmann::json resolved = header;
    resolve(resolved, arrays_, offsets_, prefix_size + header_size);
    text = resolved.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
    if (text.size() <= header_size) break;
    header_size = round_up4(text.size());
  }
  text.resize(header_size, ' ');
  std::string out(prefix_size + header_size + area_size_, '\0');
  std::memcpy(out.data(), magic, 4);
  const uint32_t version = protocol_version, length = static_cast<uint32_t>(header_size);
  std::memcpy(out.data() + 4, &version, 4);
  std::memcpy(out.data() + 8, &length, 4);
  std::memcpy(out.data() + prefix_size, text.data(), header_size);
  for (size_t i = 0; i < arrays_.size(); ++i) {
    const auto& b = arrays_[i]->bytes;
    if (!b.empty()) std::memcpy(out.data() + prefix_size + header_size + offsets_[i], b.data(), b.size());
  }
  arrays_.clear();
  offsets_.clear();
  area_size_ = 0;
  return out;
}

ParsedMessage parse_message(std::span<const std::byte> bytes) {
  if (bytes.size() < prefix_size)
    throw MessageError("byte 0: message of " + std::to_string(bytes.size()) + " bytes is shorter than its prefix");
  if (std::memcmp(bytes.data(), magic, 4) != 0) throw MessageError("byte 0: not the magic MSKV");
  if (const auto v = read_u32(bytes, 4); v != protocol_version)
    throw MessageError("byte 4: protocol version " + std::to_string(v) + ", expected " +
                       std::to_string(protocol_version));
  const size_t length = read_u32(bytes, 8);
  if (length % 4 != 0 || length > bytes.size() - prefix_size)
    throw MessageError("byte 8: header length " + std::to_string(length) + " in a message of " +
                       std::to_string(bytes.size()) + " bytes");
  const auto* text = reinterpret_cast<const char*>(bytes.data() + prefix_size);
  if (const auto* nul = static_cast<const char*>(std::memchr(text, 0, length)))
    throw MessageError("byte " + std::to_string(prefix_size + static_cast<size_t>(nul - text)) +
                       ": a NUL in the header");
  ParsedMessage m{.header = nlohmann::json::parse(text, text + length, nullptr, false), .bytes = bytes};
  if (m.header.is_discarded() || !m.header.is_object()) throw MessageError("byte 12: the header is not a JSON object");
  return m;
}

namespace {

template <class T>
std::vector<T> read_array(std::span<const std::byte> bytes, const nlohmann::json& ref, ArrayType want) {
  if (!ref.is_object() || !ref.contains("offset") || !ref.contains("count") || !ref.contains("type") ||
      !ref["offset"].is_number_unsigned() || !ref["count"].is_number_unsigned() || !ref["type"].is_string())
    throw MessageError("malformed array reference " + ref.dump());
  if (ref["type"].get<std::string>() != to_string(want))
    throw MessageError("array of type " + ref["type"].get<std::string>() + ", expected " + to_string(want));
  const auto offset = ref["offset"].get<uint64_t>(), count = ref["count"].get<uint64_t>();
  const uint64_t size = element_size(want);
  if (offset % size != 0 || offset > bytes.size() || count > (bytes.size() - offset) / size)
    throw MessageError("array at byte " + std::to_string(offset) + " of " + std::to_string(count) +
                       " elements is outside the message of " + std::to_string(bytes.size()) + " bytes");
  std::vector<T> out(count);
  if (count) std::memcpy(out.data(), bytes.data() + offset, count * size);
  return out;
}

}  // namespace

std::vector<float> ParsedMessage::floats(const nlohmann::json& ref) const {
  return read_array<float>(bytes, ref, ArrayType::f32);
}
std::vector<uint32_t> ParsedMessage::indices(const nlohmann::json& ref) const {
  return read_array<uint32_t>(bytes, ref, ArrayType::u32);
}
std::vector<uint8_t> ParsedMessage::flags(const nlohmann::json& ref) const {
  return read_array<uint8_t>(bytes, ref, ArrayType::u8);
}

}  // namespace msk::viewer
