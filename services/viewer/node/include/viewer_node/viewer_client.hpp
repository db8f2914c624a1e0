#pragma once
// A WebSocket client of the bridge for tests and benchmarks (and for programs that want the
// browser's view of the scene): connects to /ws, reads every message on a thread of its own
// into a queue stamped with its receive time, and can stop reading (a slow browser) or send
// text commands and raw bytes.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

namespace msk::viewer {

/// Thrown when the client cannot connect or the handshake fails.
class ClientError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Settings of the client. Built with designated initialisers.
struct ViewerClientOptions {
  int receive_buffer_bytes = 0;  ///< kernel receive buffer (0: the system's), set before connecting
  bool reading = true;           ///< start reading at once (else resume_reading() starts it)
};

/// A message received, with when (ns since the Unix epoch, system clock).
struct ReceivedMessage {
  std::string bytes;
  bool binary = true;
  int64_t receive_ns = 0;
};

/// An HTTP response: status code, content type and body.
struct HttpResponse {
  int status = 0;
  std::string content_type;
  std::string body;
};

/// GETs `target` (e.g. "/status.json") from the bridge at host:port over HTTP/1.1.
/// \throws ClientError naming the address when the request fails.
HttpResponse http_get(const std::string& host, uint16_t port, const std::string& target);

class ViewerClient {
 public:
  /// Connects to ws://host:port/ws. \throws ClientError naming the address.
  ViewerClient(const std::string& host, uint16_t port, ViewerClientOptions options = {});
  /// Closes the connection (without the closing handshake) and stops the thread.
  ~ViewerClient();
  ViewerClient(const ViewerClient&) = delete;
  ViewerClient& operator=(const ViewerClient&) = delete;

  /// The next message received, waiting up to `timeout`; nullopt on timeout or once closed.
  std::optional<ReceivedMessage> next(std::chrono::milliseconds timeout);
  /// Messages received and not yet taken by next().
  size_t queued() const;
  /// Stops reading from the socket (what the bridge sends then waits in the kernel buffers).
  void pause_reading();
  /// Reads again.
  void resume_reading();
  /// Sends a text message (a command, or garbage).
  void send_text(const std::string& text);
  /// Sends a binary message.
  void send_binary(const std::string& bytes);
  /// Writes `bytes` to the TCP connection as they are, outside WebSocket framing (a protocol
  /// violation for the bridge to survive).
  void send_raw(const std::string& bytes);
  /// True once the connection ended (closed by the bridge or failed).
  bool closed() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace msk::viewer
