#pragma once
// What the server's sessions share: the scene, the options, the counters and the registry of
// WebSocket sessions to notify. Private to the server.
#include <viewer_node/viewer_server.hpp>

#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>

#include <filesystem>
#include <mutex>
#include <optional>
#include <string_view>
#include <thread>
#include <vector>

namespace msk::viewer {

class WebSocketSession;
class FoxgloveSession;

struct ViewerServer::State {
  State(const Scene& s, ProblemLog& p, ServerOptions o, FoxgloveChannels* f)
      : scene(s), problems(p), options(std::move(o)), foxglove(f) {}

  /// Registers a session for notify(); it is forgotten once it is gone.
  void add_session(const std::shared_ptr<WebSocketSession>& session);
  void add_foxglove_session(const std::shared_ptr<FoxgloveSession>& session);
  /// Tells every live session that the scene changed.
  void notify_sessions();
  void notify_foxglove_sessions(uint32_t channel, const std::string& key);
  /// Applies `change` to the counters under the lock.
  template <class F>
  void count(F&& change) {
    std::lock_guard lock(mutex);
    change(counters);
  }

  const Scene& scene;
  ProblemLog& problems;
  const ServerOptions options;
  FoxgloveChannels* const foxglove;  ///< null: no Foxglove protocol
  boost::asio::io_context io{1};
  boost::asio::ip::tcp::acceptor acceptor{io};
  uint16_t port = 0;
  mutable std::mutex mutex;  ///< guards counters and sessions
  ServerCounters counters;
  std::vector<std::weak_ptr<WebSocketSession>> sessions;
  std::vector<std::weak_ptr<FoxgloveSession>> foxglove_sessions;
  std::thread thread;
};

/// A static file of the web root.
struct StaticFile {
  std::string body;
  std::string content_type;
};

/// The file of the web root that `target` (the request target, e.g. "/src/main.js?x") names:
/// "/" is index.html; a target with "..", a backslash or a NUL names nothing. Empty when there
/// is no such regular file (static_files.cpp).
std::optional<StaticFile> read_static_file(const std::filesystem::path& web_root, std::string_view target);

}  // namespace msk::viewer
