// libFuzzer target of the viewer bridge's message reader (PROTOCOL.md): any input either parses
// or throws MessageError; a parsed message's header is a JSON object, and every object in it
// that looks like an array reference ({"offset", "count", "type"}) is read with floats, indices
// and flags, each of which returns exactly `count` elements from inside the message or throws
// MessageError. The same input as a Foxglove client's text either is a subscribe /
// unsubscribe or throws FoxgloveProtocolError. Any other exception, or a read outside the
// input, is a crash.
#include <viewer/foxglove_protocol.hpp>
#include <viewer/message.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

namespace {

/// Reads `ref` as an array of each type; checks what a successful read returns.
void read_reference(const msk::viewer::ParsedMessage& m, const nlohmann::json& ref) {
  const auto check = [&](auto read, uint64_t element_size) {
    try {
      const auto values = read();
      const auto offset = ref["offset"].get<uint64_t>(), count = ref["count"].get<uint64_t>();
      if (values.size() != count) std::abort();
      if (offset > m.bytes.size() || count * element_size > m.bytes.size() - offset) std::abort();
    } catch (const msk::viewer::MessageError&) {
    }
  };
  check([&] { return m.floats(ref); }, 4);
  check([&] { return m.indices(ref); }, 4);
  check([&] { return m.flags(ref); }, 1);
}

}  // namespace

/// A Foxglove client's text: an operation the viewer serves, or FoxgloveProtocolError.
void parse_foxglove(const uint8_t* data, size_t size) {
  try {
    const auto m =
        msk::viewer::parse_foxglove_client_message(std::string_view(reinterpret_cast<const char*>(data), size));
    if (const auto* s = std::get_if<msk::viewer::FoxgloveSubscribe>(&m); s && s->subscriptions.size() > size)
      std::abort();
  } catch (const msk::viewer::FoxgloveProtocolError&) {
  }
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  parse_foxglove(data, size);
  msk::viewer::ParsedMessage m;
  try {
    m = msk::viewer::parse_message(std::as_bytes(std::span(data, size)));
  } catch (const msk::viewer::MessageError&) {
    return 0;
  }
  if (!m.header.is_object() || m.bytes.size() != size) std::abort();
  // Walk the header without recursion (it may be nested deeply).
  std::vector<const nlohmann::json*> pending = {&m.header};
  while (!pending.empty()) {
    const nlohmann::json* node = pending.back();
    pending.pop_back();
    if (node->is_object() && node->contains("offset") && node->contains("count") && node->contains("type"))
      read_reference(m, *node);
    if (node->is_structured())
      for (const auto& child : *node) pending.push_back(&child);
  }
  return 0;
}
