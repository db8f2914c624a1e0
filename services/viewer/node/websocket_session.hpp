#pragma once
// One browser's WebSocket: the model, then frame messages with one write in flight at most,
// each composed from the newest scene when the previous write completed; its text commands
// (pause, resume, model) read meanwhile. Private to the server.
#include "server_state.hpp"

#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/message.hpp>
#include <boost/beast/http/string_body.hpp>
#include <boost/beast/websocket/stream.hpp>

namespace msk::viewer {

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
  void on_write(boost::beast::error_code ec, size_t bytes);
  void end(boost::beast::error_code ec, const char* during);

  ViewerServer::State& state_;
  boost::beast::websocket::stream<boost::beast::tcp_stream> ws_;
  std::string peer_;
  boost::beast::flat_buffer in_;
  ClientCursor cursor_;
  OutgoingMessage out_;  ///< the message in flight
  bool writing_ = false, open_ = false, ended_ = false;
};

}  // namespace msk::viewer
