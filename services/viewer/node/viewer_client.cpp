// The bridge's WebSocket client (Boost.Beast) with a reading thread.
#include <viewer_node/viewer_client.hpp>

#include <bus/sample_info.hpp>

#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/write.hpp>
#include <boost/beast/core/flat_buffer.hpp>
#include <boost/beast/core/tcp_stream.hpp>
#include <boost/beast/http/read.hpp>
#include <boost/beast/http/string_body.hpp>
#include <boost/beast/http/write.hpp>
#include <boost/beast/websocket/stream.hpp>

#include <boost/beast/core/buffers_to_string.hpp>

#include <condition_variable>
#include <deque>
#include <future>
#include <mutex>
#include <thread>

namespace msk::viewer {

namespace asio = boost::asio;
namespace beast = boost::beast;
using tcp = asio::ip::tcp;

struct ViewerClient::Impl {
  asio::io_context io{1};
  beast::websocket::stream<beast::tcp_stream> ws{io};
  beast::flat_buffer buffer;
  mutable std::mutex mutex;
  std::condition_variable arrived;
  std::deque<ReceivedMessage> queue;
  bool reading = false, read_pending = false, closed = false;
  std::thread thread;

  void read() {
    // On the I/O thread.
    if (!reading || read_pending || closed) return;
    read_pending = true;
    ws.async_read(buffer, [this](beast::error_code ec, size_t) {
      read_pending = false;
      std::lock_guard lock(mutex);
      if (ec) {
        closed = true;
      } else {
        queue.push_back(
            {.bytes = beast::buffers_to_string(buffer.data()), .binary = ws.got_binary(), .receive_ns = bus::now_ns()});
        buffer.consume(buffer.size());
      }
      arrived.notify_all();
      if (!ec) asio::post(io, [this] { read(); });
    });
  }
};

ViewerClient::ViewerClient(const std::string& host, uint16_t port, ViewerClientOptions options)
    : impl_(std::make_unique<Impl>()) {
  const auto where = "ws://" + host + ":" + std::to_string(port) + "/ws";
  try {
    auto& socket = beast::get_lowest_layer(impl_->ws).socket();
    const tcp::endpoint endpoint(asio::ip::make_address(host), port);
    socket.open(endpoint.protocol());
    if (options.receive_buffer_bytes > 0)
      socket.set_option(asio::socket_base::receive_buffer_size(options.receive_buffer_bytes));
    socket.connect(endpoint);
    impl_->ws.handshake(host + ":" + std::to_string(port), "/ws");
  } catch (const boost::system::system_error& e) {
    throw ClientError("cannot connect to " + where + ": " + e.code().message());
  }
  impl_->reading = options.reading;
  impl_->read();
  impl_->thread = std::thread([this] {
    // Run until the destructor stops it, also while no read is pending.
    auto guard = asio::make_work_guard(impl_->io);
    impl_->io.run();
  });
}

ViewerClient::~ViewerClient() {
  impl_->io.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

std::optional<ReceivedMessage> ViewerClient::next(std::chrono::milliseconds timeout) {
  std::unique_lock lock(impl_->mutex);
  impl_->arrived.wait_for(lock, timeout, [this] { return !impl_->queue.empty() || impl_->closed; });
  if (impl_->queue.empty()) return std::nullopt;
  auto m = std::move(impl_->queue.front());
  impl_->queue.pop_front();
  return m;
}

size_t ViewerClient::queued() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->queue.size();
}

void ViewerClient::pause_reading() {
  std::promise<void> done;
  asio::post(impl_->io, [this, &done] {
    impl_->reading = false;
    done.set_value();
  });
  done.get_future().wait();
}

void ViewerClient::resume_reading() {
  asio::post(impl_->io, [this] {
    impl_->reading = true;
    impl_->read();
  });
}

namespace {

/// Runs `write` on the client's I/O thread and waits for it.
template <class F>
void on_io_thread(asio::io_context& io, F&& write) {
  std::promise<void> done;
  asio::post(io, [&] {
    try {
      write();
    } catch (...) {
      // A write to a connection the bridge closed: the reader sees the close.
    }
    done.set_value();
  });
  done.get_future().wait();
}

}  // namespace

void ViewerClient::send_text(const std::string& text) {
  on_io_thread(impl_->io, [&] {
    impl_->ws.text(true);
    impl_->ws.write(asio::buffer(text));
  });
}

void ViewerClient::send_binary(const std::string& bytes) {
  on_io_thread(impl_->io, [&] {
    impl_->ws.binary(true);
    impl_->ws.write(asio::buffer(bytes));
  });
}

void ViewerClient::send_raw(const std::string& bytes) {
  on_io_thread(impl_->io, [&] { asio::write(beast::get_lowest_layer(impl_->ws).socket(), asio::buffer(bytes)); });
}

HttpResponse http_get(const std::string& host, uint16_t port, const std::string& target) {
  namespace http = beast::http;
  try {
    asio::io_context io;
    beast::tcp_stream stream(io);
    stream.connect(tcp::endpoint(asio::ip::make_address(host), port));
    http::request<http::string_body> request{http::verb::get, target, 11};
    request.set(http::field::host, host + ":" + std::to_string(port));
    http::write(stream, request);
    beast::flat_buffer buffer;
    http::response<http::string_body> response;
    http::read(stream, buffer, response);
    beast::error_code ec;
    stream.socket().shutdown(tcp::socket::shutdown_both, ec);
    return {.status = static_cast<int>(response.result_int()),
            .content_type = std::string(response[http::field::content_type]),
            .body = std::move(response.body())};
  } catch (const boost::system::system_error& e) {
    throw ClientError("GET http://" + host + ":" + std::to_string(port) + target + ": " + e.code().message());
  }
}

bool ViewerClient::closed() const {
  std::lock_guard lock(impl_->mutex);
  return impl_->closed;
}

}  // namespace msk::viewer
