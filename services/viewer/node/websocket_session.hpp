#pragma once
// One browser's WebSocket: the model, then frame messages with one write in flight at most,
// each composed from the newest scene when the previous write completed; its text commands
// (pause, resume, model, rate N) read meanwhile; frames at most at the browser's rate, the
// items that change meanwhile gathered into the next one. Private to the server.
#include <viewer_node/server_state.hpp>

#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/message.hpp>
#include <boost/beast/http/string_body.hpp>
#include <boost/beast/websocket/stream.hpp>

namespace msk::viewer {

/// Whether `ec` ends a WebSocket the ordinary way (closed by the peer, the peer gone, the
/// server stopping): not worth a problem report. Both kinds of session use it.
inline bool ordinary_close(const boost::beast::error_code& ec) {
  return ec == boost::beast::websocket::error::closed || ec == boost::asio::error::eof ||
         ec == boost::asio::error::connection_reset || ec == boost::asio::error::operation_aborted;
}

class WebSocketSession : public std::enable_shared_from_this<WebSocketSession> {
 public:
  using Request = boost::beast::http::request<boost::beast::http::string_body>;

  WebSocketSession(ViewerServer::State& state, boost::asio::ip::tcp::socket socket);
  /// Completes the upgrade, then sends and reads until the browser goes.
  void start(Request request);
  /// The scene changed: send unless a write is in flight (any thread).
  void notify();

 private:
  void on_accept(boost::beast::error_code ec);
  void read();
  void on_read(boost::beast::error_code ec, size_t bytes);
  void handle_command(const std::string& text);
  void send();
  /// True (and the pacing timer armed) when a frame now would exceed the browser's rate.
  bool hold_for_rate();
  void on_write(boost::beast::error_code ec, size_t bytes);
  void end(boost::beast::error_code ec, const char* during);

  ViewerServer::State& state_;
  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  std::string peer_;
  boost::beast::flat_buffer in_;
  ClientCursor cursor_;
  OutgoingMessage out_;  ///< the message in flight
  bool writing_ = false, open_ = false, ended_ = false;
  double rate_hz_;  ///< most frame messages a second (0: as fast as the browser reads)
  boost::asio::steady_timer pace_;
  bool pacing_ = false;  ///< the timer is armed
  std::chrono::steady_clock::time_point last_frame_{};
};

}  // namespace msk::viewer
