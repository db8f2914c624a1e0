// One browser's WebSocket session (Boost.Beast): back-pressure by one write in flight.
#include "websocket_session.hpp"

#include <boost/asio/buffer.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/websocket/rfc6455.hpp>

#include <cstdlib>
#include <optional>

namespace msk::viewer {

namespace beast = boost::beast;
namespace websocket = beast::websocket;

namespace {

/// A browser's text as it can be put in a log line: at most 60 printable characters.
std::string printable(const std::string& text) {
  std::string out;
  for (const char c : text.substr(0, 60)) out += (c >= 0x20 && c < 0x7f) ? c : '?';
  return text.size() > 60 ? out + "..." : out;
}

/// The rate of a "rate N" command (0 <= N <= 1000 frames a second), else nullopt.
std::optional<double> parse_rate(const std::string& text) {
  if (!text.starts_with("rate ")) return std::nullopt;
  char* end = nullptr;
  const double rate = std::strtod(text.c_str() + 5, &end);
  if (end == text.c_str() + 5 || *end != '\0' || !(rate >= 0 && rate <= 1000)) return std::nullopt;
  return rate;
}

}  // namespace

WebSocketSession::WebSocketSession(ViewerServer::State& state, boost::asio::ip::tcp::socket socket)
    : state_(state), ws_(std::move(socket)), rate_hz_(state.options.max_frame_rate_hz), pace_(ws_.get_executor()) {
  beast::error_code ec;
  const auto remote = beast::get_lowest_layer(ws_).socket().remote_endpoint(ec);
  peer_ = ec ? "browser" : "browser " + remote.address().to_string() + ":" + std::to_string(remote.port());
  if (const int bytes = state_.options.send_buffer_bytes; bytes > 0)
    beast::get_lowest_layer(ws_).socket().set_option(boost::asio::socket_base::send_buffer_size(bytes), ec);
  beast::get_lowest_layer(ws_).socket().set_option(boost::asio::ip::tcp::no_delay(true), ec);
}

void WebSocketSession::start(Request request) {
  // The HTTP session's timeout is for requests; a viewer may stay connected for hours.
  beast::get_lowest_layer(ws_).expires_never();
  ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
  ws_.read_message_max(state_.options.max_browser_message_bytes);
  ws_.async_accept(request, [self = shared_from_this()](beast::error_code ec) { self->on_accept(ec); });
}

void WebSocketSession::on_accept(beast::error_code ec) {
  if (ec) return end(ec, "the WebSocket handshake");
  open_ = true;
  state_.count([](ServerCounters& c) {
    ++c.connections;
    ++c.browsers;
  });
  state_.add_session(shared_from_this());
  send();
  read();
}

void WebSocketSession::notify() {
  boost::asio::post(ws_.get_executor(), [self = shared_from_this()] { self->send(); });
}

void WebSocketSession::read() {
  ws_.async_read(in_, [self = shared_from_this()](beast::error_code ec, size_t n) { self->on_read(ec, n); });
}

void WebSocketSession::on_read(beast::error_code ec, size_t bytes) {
  if (ec) return end(ec, "reading");
  state_.count([](ServerCounters& c) { ++c.browser_messages; });
  if (ws_.got_text()) {
    handle_command(beast::buffers_to_string(in_.data()));
  } else {
    state_.count([](ServerCounters& c) { ++c.bad_browser_messages; });
    state_.problems.report("browser message", peer_ + " sent a binary message of " + std::to_string(bytes) +
                                                  " bytes; ignored (the bridge takes text commands only)");
  }
  in_.consume(in_.size());
  send();
  read();
}

void WebSocketSession::handle_command(const std::string& text) {
  if (text == "pause") {
    cursor_.paused = true;
  } else if (text == "resume") {
    cursor_.paused = false;
  } else if (text == "model") {
    cursor_.model_generation = 0;
  } else if (const auto rate = parse_rate(text)) {
    rate_hz_ = *rate;
  } else {
    state_.count([](ServerCounters& c) { ++c.bad_browser_messages; });
    state_.problems.report("browser message", peer_ + " sent '" + printable(text) +
                                                  "', which is not a command (pause, resume, model, rate N); ignored");
  }
}

bool WebSocketSession::hold_for_rate() {
  if (rate_hz_ <= 0 || cursor_.model_generation == 0) return false;
  const auto due = last_frame_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                     std::chrono::duration<double>(1.0 / rate_hz_));
  if (std::chrono::steady_clock::now() >= due) return false;
  pacing_ = true;
  pace_.expires_at(due);
  pace_.async_wait([self = shared_from_this()](beast::error_code ec) {
    self->pacing_ = false;
    if (!ec) self->send();
  });
  return true;
}

void WebSocketSession::send() {
  if (!open_ || writing_ || pacing_ || hold_for_rate()) return;
  std::optional<OutgoingMessage> next;
  try {
    next = state_.scene.next_message(cursor_);
  } catch (const std::exception& e) {
    state_.problems.report("compose", peer_ + ": a message could not be composed: " + e.what());
    return;
  }
  if (!next) return;
  out_ = std::move(*next);
  if (!out_.model) last_frame_ = std::chrono::steady_clock::now();
  writing_ = true;
  ws_.binary(true);
  ws_.async_write(boost::asio::buffer(*out_.bytes),
                  [self = shared_from_this()](beast::error_code ec, size_t n) { self->on_write(ec, n); });
}

void WebSocketSession::on_write(beast::error_code ec, size_t bytes) {
  writing_ = false;
  if (ec) return end(ec, "writing");
  const bool model = out_.model;
  state_.count([&](ServerCounters& c) {
    ++c.messages_sent;
    c.bytes_sent += bytes;
    if (model) ++c.models_sent;
  });
  out_ = {};
  send();
}

void WebSocketSession::end(beast::error_code ec, const char* during) {
  if (ended_) return;
  ended_ = true;
  if (!ordinary_close(ec))
    state_.problems.report("browser connection",
                           peer_ + ": connection closed after an error " + during + ": " + ec.message());
  if (open_) state_.count([](ServerCounters& c) { --c.browsers; });
  open_ = false;
  pace_.cancel();
}

}  // namespace msk::viewer
