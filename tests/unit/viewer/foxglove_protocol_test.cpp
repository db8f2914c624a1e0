// A Foxglove client's text operations as the viewer reads them (Foxglove's WebSocket protocol,
// foxglove.websocket.v1: subscribe and unsubscribe), and the errors that answer anything else.
#include <viewer/foxglove_protocol.hpp>

#include <gtest/gtest.h>

namespace {

using msk::viewer::FoxgloveProtocolError;
using msk::viewer::FoxgloveSubscribe;
using msk::viewer::FoxgloveUnsubscribe;
using msk::viewer::parse_foxglove_client_message;

std::string error_of(std::string_view text) {
  try {
    parse_foxglove_client_message(text);
  } catch (const FoxgloveProtocolError& e) {
    return e.what();
  }
  return "";
}

TEST(FoxgloveProtocol, SubscribeGivesTheClientsIdsAndChannels) {
  const auto m = parse_foxglove_client_message(
      R"({"op":"subscribe","subscriptions":[{"id":0,"channelId":13},{"id":7,"channelId":1}]})");
  const auto& s = std::get<FoxgloveSubscribe>(m);
  ASSERT_EQ(s.subscriptions.size(), 2u);
  EXPECT_EQ(s.subscriptions[0], std::make_pair(0u, 13u));
  EXPECT_EQ(s.subscriptions[1], std::make_pair(7u, 1u));
}

TEST(FoxgloveProtocol, UnsubscribeGivesTheSubscriptionIds) {
  const auto m = parse_foxglove_client_message(R"({"op":"unsubscribe","subscriptionIds":[3,4294967295]})");
  EXPECT_EQ(std::get<FoxgloveUnsubscribe>(m).subscription_ids, (std::vector<uint32_t>{3, 4294967295u}));
}

TEST(FoxgloveProtocol, AnythingElseIsAnErrorSayingWhy) {
  EXPECT_NE(error_of("not json").find("not a JSON object"), std::string::npos);
  EXPECT_NE(error_of("[1,2]").find("not a JSON object"), std::string::npos);
  EXPECT_NE(error_of(R"({"op":5})").find("\"op\""), std::string::npos);
  EXPECT_NE(error_of(R"({"op":"advertise","channels":[]})").find("'advertise' is not supported"), std::string::npos);
  EXPECT_NE(error_of(R"({"op":"subscribe"})").find("\"subscriptions\""), std::string::npos);
  EXPECT_NE(error_of(R"({"op":"subscribe","subscriptions":[{"id":1}]})").find("channelId"), std::string::npos);
  EXPECT_NE(error_of(R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":2}]})").find("32-bit"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"op":"subscribe","subscriptions":[{"id":4294967296,"channelId":2}]})").find("32-bit"),
            std::string::npos);
  EXPECT_NE(error_of(R"({"op":"unsubscribe","subscriptionIds":["a"]})").find("32-bit"), std::string::npos);
}

}  // namespace
