#pragma once
// One Foxglove client's WebSocket (subprotocol foxglove.websocket.v1): serverInfo and the
// advertisement of every channel first, then subscribe / unsubscribe from the client and
// message frames (opcode 1, subscription id, receive time, plain CDR) for what it subscribed
// to. One write in flight at most; what changes meanwhile is remembered per channel and key,
// and the newest message of each is sent next, so a slow client gets newer frames and nothing
// queues up. A client message that is not JSON or not a known operation is answered with a
// status message, logged and counted; the connection stays. Private to the server.
#include <viewer_node/foxglove_channels.hpp>
#include <viewer_node/server_state.hpp>

#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/message.hpp>
#include <boost/beast/http/string_body.hpp>
#include <boost/beast/websocket/stream.hpp>

#include <array>
#include <deque>
#include <map>
#include <set>
#include <string>

namespace msk::viewer {

/// The WebSocket subprotocol of Foxglove's protocol.
inline constexpr const char* foxglove_subprotocol = "foxglove.websocket.v1";

class FoxgloveSession : public std::enable_shared_from_this<FoxgloveSession> {
 public:
  using Request = boost::beast::http::request<boost::beast::http::string_body>;

  FoxgloveSession(ViewerServer::State& state, FoxgloveChannels& channels, boost::asio::ip::tcp::socket socket);
  /// Completes the upgrade (answering with the subprotocol), then serves until the client goes.
  void start(Request request);
  /// `key` of `channel` has a newer message (any thread).
  void notify(uint32_t channel, std::string key);

 private:
  void on_accept(boost::beast::error_code ec);
  void read();
  void on_read(boost::beast::error_code ec, size_t bytes);
  void handle(const std::string& text);
  void subscribe(uint32_t subscription, uint32_t channel);
  void mark(uint32_t channel, const std::string& key);
  void send_status(int level, const std::string& message);
  void send();
  void on_write(boost::beast::error_code ec, size_t bytes);
  void end(boost::beast::error_code ec, const char* during);

  ViewerServer::State& state_;
  FoxgloveChannels& channels_;
  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  std::string peer_;
  boost::beast::flat_buffer in_;
  std::map<uint32_t, uint32_t> subscription_of_channel_;  ///< channel -> the client's subscription id
  std::deque<std::string> texts_;                         ///< JSON to send, before any message frame
  std::deque<std::pair<uint32_t, std::string>> dirty_;    ///< (channel, key) with a newer message, oldest first
  std::set<std::pair<uint32_t, std::string>> dirty_set_;
  // The write in flight: a text, or a frame header and the slot's bytes it points into.
  std::string text_out_;
  std::array<unsigned char, 13> header_out_{};
  FoxgloveSlot slot_out_;
  bool writing_ = false, open_ = false, ended_ = false;
};

}  // namespace msk::viewer
