#include <viewer/foxglove_protocol.hpp>

#include <nlohmann/json.hpp>

#include <limits>
#include <string>

namespace msk::viewer {
namespace {

using nlohmann::json;

uint32_t id_of(const json& v, const char* what) {
  if (!v.is_number_unsigned() || v.get<uint64_t>() > std::numeric_limits<uint32_t>::max())
    throw FoxgloveProtocolError(std::string(what) + " is not an unsigned 32-bit id");
  return v.get<uint32_t>();
}

const json& array_of(const json& j, const char* key, const std::string& op) {
  const auto it = j.find(key);
  if (it == j.end() || !it->is_array()) throw FoxgloveProtocolError("'" + op + "' without an array \"" + key + "\"");
  return *it;
}

}  // namespace

FoxgloveClientMessage parse_foxglove_client_message(std::string_view text) {
  const json j = json::parse(text, nullptr, false);
  if (j.is_discarded() || !j.is_object() || !j.contains("op") || !j["op"].is_string())
    throw FoxgloveProtocolError("a message that is not a JSON object with an \"op\" was ignored");
  const std::string op = j["op"].get<std::string>().substr(0, 40);
  if (op == "subscribe") {
    FoxgloveSubscribe s;
    for (const auto& e : array_of(j, "subscriptions", op)) {
      if (!e.is_object() || !e.contains("id") || !e.contains("channelId"))
        throw FoxgloveProtocolError("'subscribe': a subscription without \"id\" and \"channelId\"");
      s.subscriptions.emplace_back(id_of(e["id"], "a subscription's \"id\""),
                                   id_of(e["channelId"], "a subscription's \"channelId\""));
    }
    return s;
  }
  if (op == "unsubscribe") {
    FoxgloveUnsubscribe u;
    for (const auto& id : array_of(j, "subscriptionIds", op))
      u.subscription_ids.push_back(id_of(id, "a subscription id"));
    return u;
  }
  throw FoxgloveProtocolError("operation '" + op + "' is not supported (subscribe, unsubscribe)");
}

}  // namespace msk::viewer
