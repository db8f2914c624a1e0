#pragma once
// The bridge's HTTP and WebSocket server (Boost.Beast, one I/O thread): serves the page's files
// from a web root and /status.json, streams the scene to every browser on /ws (PROTOCOL.md),
// and serves Foxglove clients with Foxglove's WebSocket protocol (foxglove_session.hpp). Each browser has at most one
// message in flight; when its write completes it is sent the next message composed from the newest scene, so a slow
// browser gets fewer, newer frames and nothing queues up. Bad requests and garbage from a browser are logged, counted
// and ignored (a WebSocket protocol violation closes that browser's connection only).
#include <viewer/problem_log.hpp>
#include <viewer/scene.hpp>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>

namespace msk::viewer {

class FoxgloveChannels;

/// Thrown when the server cannot listen.
class ServerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Settings of the server. Built with designated initialisers.
struct ServerOptions {
  std::string address = "127.0.0.1";        ///< where to listen: loopback unless asked otherwise
  uint16_t port = 8080;                     ///< 0: any free port (see ViewerServer::port())
  std::filesystem::path web_root;           ///< the page's files (index.html and its scripts)
  size_t max_browser_message_bytes = 4096;  ///< a longer message from a browser closes it
  /// Kernel send buffer per browser (bytes; 0: the system's). Small keeps what waits in the
  /// kernel for a slow browser, and so its lag, small.
  int send_buffer_bytes = 512 * 1024;
  /// Most frame messages a second to each browser (0: as fast as it reads them); a browser
  /// sets its own with the command "rate N". Items that change meanwhile go in the next one.
  double max_frame_rate_hz = 0;
  /// Extra fields for /status.json (the bus side's counters); called on the I/O thread.
  std::function<nlohmann::json()> status;
};

/// The server's counters.
struct ServerCounters {
  uint64_t connections = 0;    ///< WebSocket connections accepted
  uint64_t browsers = 0;       ///< connected now
  uint64_t messages_sent = 0;  ///< model and frame messages written
  uint64_t models_sent = 0;
  uint64_t bytes_sent = 0;
  uint64_t browser_messages = 0;      ///< messages browsers sent
  uint64_t bad_browser_messages = 0;  ///< of those, not a command (ignored)
  uint64_t http_requests = 0;
  uint64_t http_errors = 0;             ///< requests answered 4xx, and malformed requests
  uint64_t foxglove_clients = 0;        ///< Foxglove WebSocket clients connected now
  uint64_t foxglove_messages_sent = 0;  ///< their text and message frames written
};

class ViewerServer {
 public:
  /// Listens on options.address:port and starts the I/O thread. `scene` and `problems`
  /// must outlive the server, and `foxglove` when given: a WebSocket upgrade asking for the
  /// subprotocol foxglove.websocket.v1 (on any path) is then served its channels.
  /// \throws ServerError naming the address when it cannot listen (in use, bad address).
  ViewerServer(const Scene& scene, ProblemLog& problems, ServerOptions options, FoxgloveChannels* foxglove = nullptr);
  /// Closes every connection and stops the I/O thread.
  ~ViewerServer();
  ViewerServer(const ViewerServer&) = delete;
  ViewerServer& operator=(const ViewerServer&) = delete;

  /// The port listened on (the one chosen when options.port was 0).
  uint16_t port() const noexcept;
  /// The page's address, e.g. "http://127.0.0.1:8080/".
  std::string url() const;
  /// Tells every browser's session that the scene changed (any thread; cheap).
  void notify();
  /// Tells every Foxglove client that `key` of `channel` has a newer message (any thread).
  void notify_foxglove(uint32_t channel, const std::string& key);
  ServerCounters counters() const;
  /// /status.json's content (any thread).
  nlohmann::json status() const;

  struct State;

 private:
  std::unique_ptr<State> state_;
};

}  // namespace msk::viewer
