// One Foxglove client's WebSocket session (Boost.Beast).
#include "foxglove_session.hpp"

#include "websocket_session.hpp"

#include <viewer/foxglove_protocol.hpp>

#include <boost/asio/buffer.hpp>
#include <boost/asio/post.hpp>
#include <boost/beast/core/buffers_to_string.hpp>
#include <boost/beast/websocket/rfc6455.hpp>
#include <nlohmann/json.hpp>

#include <array>

namespace msk::viewer {

namespace beast = boost::beast;
namespace websocket = beast::websocket;
using nlohmann::json;

namespace {

constexpr int kWarning = 1, kError = 2;    // the protocol's status levels
constexpr unsigned char kMessageData = 1;  // the server's binary opcode for a message

void put_le(unsigned char* out, uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out[i] = static_cast<unsigned char>(v >> (8 * i));
}

json advertisement(const FoxgloveChannels& channels) {
  json list = json::array();
  for (const auto& c : channels.channels())
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", "cdr"},
                    {"schemaName", c.type_name},
                    {"schema", c.schema},
                    {"schemaEncoding", "omgidl"}});
  return {{"op", "advertise"}, {"channels", std::move(list)}};
}

}  // namespace

FoxgloveSession::FoxgloveSession(ViewerServer::State& state, FoxgloveChannels& channels,
                                 boost::asio::ip::tcp::socket socket)
    : state_(state), channels_(channels), ws_(std::move(socket)) {
  beast::error_code ec;
  const auto remote = beast::get_lowest_layer(ws_).socket().remote_endpoint(ec);
  peer_ =
      ec ? "Foxglove client" : "Foxglove client " + remote.address().to_string() + ":" + std::to_string(remote.port());
  if (const int bytes = state_.options.send_buffer_bytes; bytes > 0)
    beast::get_lowest_layer(ws_).socket().set_option(boost::asio::socket_base::send_buffer_size(bytes), ec);
  beast::get_lowest_layer(ws_).socket().set_option(boost::asio::ip::tcp::no_delay(true), ec);
}

void FoxgloveSession::start(Request request) {
  beast::get_lowest_layer(ws_).expires_never();
  ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
  ws_.set_option(websocket::stream_base::decorator(
      [](websocket::response_type& r) { r.set(beast::http::field::sec_websocket_protocol, foxglove_subprotocol); }));
  ws_.read_message_max(64 * 1024);
  ws_.async_accept(request, [self = shared_from_this()](beast::error_code ec) { self->on_accept(ec); });
}

void FoxgloveSession::on_accept(beast::error_code ec) {
  if (ec) return end(ec, "the WebSocket handshake");
  open_ = true;
  state_.count([](ServerCounters& c) {
    ++c.connections;
    ++c.foxglove_clients;
  });
  state_.add_foxglove_session(shared_from_this());
  channels_.client_joined();
  texts_.push_back(json{
      {"op", "serverInfo"},
      {"name", "msk-viewer"},
      {"capabilities", json::array()},
      {"supportedEncodings", json::array()},
      {"metadata",
       json::object()}}.dump());
  texts_.push_back(advertisement(channels_).dump());
  send();
  read();
}

void FoxgloveSession::notify(uint32_t channel, std::string key) {
  boost::asio::post(ws_.get_executor(), [self = shared_from_this(), channel, key = std::move(key)] {
    if (self->subscription_of_channel_.contains(channel)) {
      self->mark(channel, key);
      self->send();
    }
  });
}

void FoxgloveSession::mark(uint32_t channel, const std::string& key) {
  if (dirty_set_.emplace(channel, key).second) dirty_.emplace_back(channel, key);
}

void FoxgloveSession::read() {
  ws_.async_read(in_, [self = shared_from_this()](beast::error_code ec, size_t n) { self->on_read(ec, n); });
}

void FoxgloveSession::on_read(beast::error_code ec, size_t bytes) {
  if (ec) return end(ec, "reading");
  state_.count([](ServerCounters& c) { ++c.browser_messages; });
  if (ws_.got_text()) {
    handle(beast::buffers_to_string(in_.data()));
  } else {
    // Client binary messages publish on client channels, which this server does not offer.
    send_status(kWarning, "binary message of " + std::to_string(bytes) + " bytes ignored: no client publishing");
  }
  in_.consume(in_.size());
  send();
  read();
}

void FoxgloveSession::send_status(int level, const std::string& message) {
  state_.count([](ServerCounters& c) { ++c.bad_browser_messages; });
  state_.problems.report("foxglove message", peer_ + ": " + message);
  texts_.push_back(json{{"op", "status"}, {"level", level}, {"message", message}}.dump());
}

void FoxgloveSession::handle(const std::string& text) {
  try {
    const auto message = parse_foxglove_client_message(text);
    if (const auto* s = std::get_if<FoxgloveSubscribe>(&message))
      for (const auto& [subscription, channel] : s->subscriptions) subscribe(subscription, channel);
    else
      for (const uint32_t id : std::get<FoxgloveUnsubscribe>(message).subscription_ids)
        std::erase_if(subscription_of_channel_, [&](const auto& kv) { return kv.second == id; });
  } catch (const FoxgloveProtocolError& e) {
    send_status(kError, e.what());
  }
}

void FoxgloveSession::subscribe(uint32_t subscription, uint32_t channel) {
  const auto& all = channels_.channels();
  if (channel == 0 || channel > all.size())
    return send_status(kError,
                       "subscription " + std::to_string(subscription) + ": no channel " + std::to_string(channel));
  subscription_of_channel_[channel] = subscription;
  // What the channel holds now: the model and scene a new client needs, the newest frames.
  for (const auto& [key, slot] : channels_.slots(channel)) mark(channel, key);
}

void FoxgloveSession::send() {
  if (!open_ || writing_) return;
  if (!texts_.empty()) {
    text_out_ = std::move(texts_.front());
    texts_.pop_front();
    writing_ = true;
    ws_.text(true);
    ws_.async_write(boost::asio::buffer(text_out_),
                    [self = shared_from_this()](beast::error_code ec, size_t n) { self->on_write(ec, n); });
    return;
  }
  while (!dirty_.empty()) {
    auto [channel, key] = std::move(dirty_.front());
    dirty_.pop_front();
    dirty_set_.erase({channel, key});
    const auto sub = subscription_of_channel_.find(channel);
    auto slot = sub == subscription_of_channel_.end() ? std::nullopt : channels_.slot(channel, key);
    if (!slot) continue;  // unsubscribed meanwhile, or forgotten with its model
    slot_out_ = std::move(*slot);
    header_out_[0] = kMessageData;
    put_le(&header_out_[1], sub->second, 4);
    put_le(&header_out_[5], static_cast<uint64_t>(slot_out_.receive_ns), 8);
    const std::array<boost::asio::const_buffer, 2> frame{boost::asio::buffer(header_out_),
                                                         boost::asio::buffer(*slot_out_.cdr)};
    writing_ = true;
    ws_.binary(true);
    ws_.async_write(frame, [self = shared_from_this()](beast::error_code ec, size_t n) { self->on_write(ec, n); });
    return;
  }
}

void FoxgloveSession::on_write(beast::error_code ec, size_t bytes) {
  writing_ = false;
  if (ec) return end(ec, "writing");
  state_.count([&](ServerCounters& c) {
    ++c.foxglove_messages_sent;
    c.bytes_sent += bytes;
  });
  slot_out_ = {};
  send();
}

void FoxgloveSession::end(beast::error_code ec, const char* during) {
  if (ended_) return;
  ended_ = true;
  if (!ordinary_close(ec))
    state_.problems.report("foxglove connection",
                           peer_ + ": connection closed after an error " + during + ": " + ec.message());
  if (open_) {
    state_.count([](ServerCounters& c) { --c.foxglove_clients; });
    channels_.client_left();
  }
  open_ = false;
}

}  // namespace msk::viewer
