// The server: the listener, HTTP requests (files, /status.json, the upgrade to /ws) and notify.
#include <viewer_node/viewer_server.hpp>

#include "foxglove_session.hpp"
#include "websocket_session.hpp"

#include <boost/asio/ip/address.hpp>
#include <boost/asio/strand.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/parser.hpp>
#include <boost/beast/http/read.hpp>
#include <boost/beast/http/write.hpp>
#include <boost/beast/websocket/rfc6455.hpp>

namespace msk::viewer {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
using tcp = asio::ip::tcp;

void ViewerServer::State::add_session(const std::shared_ptr<WebSocketSession>& session) {
  std::lock_guard lock(mutex);
  std::erase_if(sessions, [](const auto& s) { return s.expired(); });
  sessions.push_back(session);
}

void ViewerServer::State::add_foxglove_session(const std::shared_ptr<FoxgloveSession>& session) {
  std::lock_guard lock(mutex);
  std::erase_if(foxglove_sessions, [](const auto& s) { return s.expired(); });
  foxglove_sessions.push_back(session);
}

void ViewerServer::State::notify_foxglove_sessions(uint32_t channel, const std::string& key) {
  std::vector<std::shared_ptr<FoxgloveSession>> live;
  {
    std::lock_guard lock(mutex);
    for (const auto& s : foxglove_sessions)
      if (auto p = s.lock()) live.push_back(std::move(p));
  }
  for (const auto& s : live) s->notify(channel, key);
}

void ViewerServer::State::notify_sessions() {
  std::vector<std::shared_ptr<WebSocketSession>> live;
  {
    std::lock_guard lock(mutex);
    for (const auto& s : sessions)
      if (auto p = s.lock()) live.push_back(std::move(p));
  }
  for (const auto& s : live) s->notify();
}

namespace {

using Response = http::response<http::string_body>;

nlohmann::json counters_json(const ServerCounters& c) {
  return {{"connections", c.connections},
          {"browsers", c.browsers},
          {"messages_sent", c.messages_sent},
          {"models_sent", c.models_sent},
          {"bytes_sent", c.bytes_sent},
          {"browser_messages", c.browser_messages},
          {"bad_browser_messages", c.bad_browser_messages},
          {"http_requests", c.http_requests},
          {"http_errors", c.http_errors},
          {"foxglove_clients", c.foxglove_clients},
          {"foxglove_messages_sent", c.foxglove_messages_sent}};
}

/// /status.json: the server's and the scene's counters, the problems, the bus side's fields.
nlohmann::json status_of(ViewerServer::State& state) {
  ServerCounters c;
  {
    std::lock_guard lock(state.mutex);
    c = state.counters;
  }
  nlohmann::json j = {
      {"server", counters_json(c)}, {"problems", state.problems.counts()}, {"last_problem", state.problems.last()}};
  const auto scene = state.scene.counters();
  j["scene"] = {{"revision", state.scene.revision()}, {"models", scene.models}, {"applied", scene.applied}};
  for (const auto& [problem, n] : scene.refused) j["scene"]["refused"][to_string(problem)] = n;
  if (state.options.status) j["bus"] = state.options.status();
  return j;
}

Response plain(unsigned version, http::status status, std::string body, const std::string& type = "text/plain") {
  Response r{status, version};
  r.set(http::field::content_type, type);
  r.set(http::field::cache_control, "no-cache");
  r.body() = std::move(body);
  r.prepare_payload();
  return r;
}

/// Whether an upgrade request offers Foxglove's subprotocol among its Sec-WebSocket-Protocol list.
bool asks_for_foxglove(const WebSocketSession::Request& request) {
  const auto offered = request[http::field::sec_websocket_protocol];
  const std::string_view list(offered.data(), offered.size());
  for (size_t at = 0; at <= list.size();) {
    const size_t comma = std::min(list.find(',', at), list.size());
    std::string_view item = list.substr(at, comma - at);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    while (!item.empty() && item.back() == ' ') item.remove_suffix(1);
    if (item == foxglove_subprotocol) return true;
    at = comma + 1;
  }
  return false;
}

/// One HTTP connection: requests answered in turn until it closes or upgrades to /ws.
class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(ViewerServer::State& state, tcp::socket socket) : state_(state), stream_(std::move(socket)) {}

  void read() {
    parser_.emplace();
    parser_->body_limit(std::uint64_t{64} * 1024);
    stream_.expires_after(std::chrono::seconds(60));
    http::async_read(stream_, buffer_, *parser_,
                     [self = shared_from_this()](beast::error_code ec, size_t) { self->on_read(ec); });
  }

 private:
  void on_read(beast::error_code ec) {
    if (ec == http::error::end_of_stream || ec == beast::error::timeout || ec == asio::error::connection_reset) {
      stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
      return;
    }
    if (ec) {
      state_.count([](ServerCounters& c) { ++c.http_errors; });
      state_.problems.report("http request", "malformed HTTP request: " + ec.message() + "; connection closed");
      return;
    }
    auto request = parser_->release();
    state_.count([](ServerCounters& c) { ++c.http_requests; });
    if (beast::websocket::is_upgrade(request)) {
      if (state_.foxglove && asks_for_foxglove(request)) {
        auto ws = std::make_shared<FoxgloveSession>(state_, *state_.foxglove, stream_.release_socket());
        return ws->start(std::move(request));
      }
      if (request.target() == "/ws") {
        auto ws = std::make_shared<WebSocketSession>(state_, stream_.release_socket());
        return ws->start(std::move(request));
      }
      return respond(plain(request.version(), http::status::not_found, "the WebSocket is at /ws\n"), false);
    }
    respond(answer(request), request.keep_alive());
  }

  Response answer(const WebSocketSession::Request& request) {
    if (request.method() != http::verb::get && request.method() != http::verb::head) {
      state_.count([](ServerCounters& c) { ++c.http_errors; });
      return plain(request.version(), http::status::method_not_allowed, "GET only\n");
    }
    const std::string_view target(request.target().data(), request.target().size());
    if (target == "/status.json" || target.starts_with("/status.json?"))
      return plain(request.version(), http::status::ok, status_of(state_).dump(), "application/json");
    auto file = read_static_file(state_.options.web_root, target);
    if (!file) {
      state_.count([](ServerCounters& c) { ++c.http_errors; });
      return plain(request.version(), http::status::not_found, "not found\n");
    }
    return plain(request.version(), http::status::ok, std::move(file->body), file->content_type);
  }

  void respond(Response response, bool keep_alive) {
    response.keep_alive(keep_alive);
    auto shared = std::make_shared<Response>(std::move(response));
    http::async_write(stream_, *shared, [self = shared_from_this(), shared, keep_alive](beast::error_code ec, size_t) {
      if (ec || !keep_alive) {
        self->stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
        return;
      }
      self->read();
    });
  }

  ViewerServer::State& state_;
  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
};

void accept(ViewerServer::State& state) {
  state.acceptor.async_accept([&state](beast::error_code ec, tcp::socket socket) {
    if (ec == asio::error::operation_aborted) return;
    if (!ec) std::make_shared<HttpSession>(state, std::move(socket))->read();
    accept(state);
  });
}

}  // namespace

ViewerServer::ViewerServer(const Scene& scene, ProblemLog& problems, ServerOptions options, FoxgloveChannels* foxglove)
    : state_(std::make_unique<State>(scene, problems, std::move(options), foxglove)) {
  const auto where = state_->options.address + ":" + std::to_string(state_->options.port);
  try {
    const tcp::endpoint endpoint(asio::ip::make_address(state_->options.address), state_->options.port);
    auto& a = state_->acceptor;
    a.open(endpoint.protocol());
    a.set_option(asio::socket_base::reuse_address(true));
    a.bind(endpoint);
    a.listen(asio::socket_base::max_listen_connections);
    state_->port = a.local_endpoint().port();
  } catch (const boost::system::system_error& e) {
    throw ServerError("the viewer cannot listen on " + where + ": " + e.code().message());
  }
  accept(*state_);
  state_->thread = std::thread([s = state_.get()] { s->io.run(); });
}

ViewerServer::~ViewerServer() {
  state_->io.stop();
  if (state_->thread.joinable()) state_->thread.join();
}

uint16_t ViewerServer::port() const noexcept { return state_->port; }

std::string ViewerServer::url() const {
  const auto& a = state_->options.address;
  const bool any = a == "0.0.0.0" || a == "::";
  return "http://" + (any ? std::string("127.0.0.1") : a) + ":" + std::to_string(port()) + "/";
}

void ViewerServer::notify() { state_->notify_sessions(); }

void ViewerServer::notify_foxglove(uint32_t channel, const std::string& key) {
  state_->notify_foxglove_sessions(channel, key);
}

ServerCounters ViewerServer::counters() const {
  std::lock_guard lock(state_->mutex);
  return state_->counters;
}

nlohmann::json ViewerServer::status() const { return status_of(*state_); }

}  // namespace msk::viewer
