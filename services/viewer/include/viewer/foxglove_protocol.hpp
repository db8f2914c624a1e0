#pragma once
/// \file What a Foxglove client sends the viewer (Foxglove's WebSocket protocol,
/// foxglove.websocket.v1): the text operations the viewer serves, read from JSON. No sockets.
#include <cstdint>
#include <stdexcept>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

namespace msk::viewer {

/// A client text that is not an operation the viewer serves; the message says why, for the
/// status the client is answered with.
class FoxgloveProtocolError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// `subscribe`: (subscription id, channel id) pairs, as the client chose them.
struct FoxgloveSubscribe {
  std::vector<std::pair<uint32_t, uint32_t>> subscriptions;
};

/// `unsubscribe`: subscription ids.
struct FoxgloveUnsubscribe {
  std::vector<uint32_t> subscription_ids;
};

using FoxgloveClientMessage = std::variant<FoxgloveSubscribe, FoxgloveUnsubscribe>;

/// Reads one text message of a client.
/// \throws FoxgloveProtocolError when it is not JSON, not an object with a string "op", an
/// operation other than subscribe / unsubscribe, or one whose fields are missing or not
/// unsigned 32-bit ids.
FoxgloveClientMessage parse_foxglove_client_message(std::string_view text);

}  // namespace msk::viewer
