#include "rtt.hpp"

#include "payload.hpp"

#include <bus/reader.hpp>
#include <bus/writer.hpp>
#include <process/child_process.hpp>
#include <wire/types.hpp>

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <mutex>
#include <memory>
#include <stdexcept>
#include <thread>

namespace bench {

bus::QosSettings rtt_qos() {
  return {.reliability = bus::Reliability::reliable, .durability = bus::Durability::volatile_, .history_depth = 1};
}

std::vector<std::string> pong_args(const Endpoint& endpoint, const std::vector<size_t>& sizes) {
  std::vector<std::string> args{"pong"};
  const auto ep = endpoint_args(endpoint);
  args.insert(args.end(), ep.begin(), ep.end());
  std::string list;
  for (size_t s : sizes) list += (list.empty() ? "" : ",") + std::to_string(s);
  args.insert(args.end(), {"--sizes", list});
  return args;
}

namespace {

using Clock = std::chrono::steady_clock;
using msk::wire::MeshPart;

constexpr size_t kLarge = 1 << 20;  // sizes from here use the large sample counts

/// The ping side's endpoints and its sequence counter. Echoes are taken on the bus's
/// inline (listener-thread) path and stamped there, as ddsperf's listener mode does.
class Pinger {
 public:
  Pinger(const bus::Participant& participant, size_t size)
      : writer_(participant, ping_topic(size), rtt_qos()), reader_(participant, pong_topic(size), rtt_qos()) {
    reader_.on_data_inline([this](bus::Received<MeshPart>&& echo) {
      const auto now = Clock::now();
      std::lock_guard lock(mutex_);
      // An echo of an earlier, timed-out ping may still arrive: only ours stops the clock.
      if (echo.data.revision != seq_ || echo.data.vertices.size() != expected_vertices_) return;
      arrival_ = now;
      arrived_ = true;
      arrived_cv_.notify_one();
    });
  }
  ~Pinger() { reader_.on_data_inline({}); }

  /// Sends `mesh` with the next sequence number and waits up to `timeout` for its echo.
  /// Returns the round trip in microseconds, or a negative value on timeout.
  double round_trip(MeshPart& mesh, std::chrono::milliseconds timeout) {
    {
      std::lock_guard lock(mutex_);
      mesh.revision = ++seq_;
      expected_vertices_ = mesh.vertices.size();
      arrived_ = false;
    }
    const auto start = Clock::now();
    writer_.write(mesh);
    std::unique_lock lock(mutex_);
    if (!arrived_cv_.wait_until(lock, start + timeout, [&] { return arrived_; })) return -1.0;
    return std::chrono::duration<double, std::micro>(arrival_ - start).count();
  }

  bus::Writer<MeshPart>& writer() { return writer_; }
  bus::Reader<MeshPart>& reader() { return reader_; }

 private:
  bus::Writer<MeshPart> writer_;
  std::mutex mutex_;
  std::condition_variable arrived_cv_;
  uint32_t seq_ = 0;
  size_t expected_vertices_ = 0;
  bool arrived_ = false;
  Clock::time_point arrival_;
  bus::Reader<MeshPart> reader_;  // last: its inline callback uses the members above
};

/// Pings until the first echo comes back: matched is not proof of delivery (a Fast DDS
/// writer's first samples to a volatile Cyclone reader can be lost), so lost pings are re-sent.
void establish(Pinger& pinger, MeshPart& mesh, msk::process::ChildProcess& pong, std::chrono::seconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (Clock::now() < deadline) {
    if (pinger.round_trip(mesh, std::chrono::milliseconds(500)) >= 0) return;
    if (pong.wait(std::chrono::milliseconds(0))) throw std::runtime_error("the pong process exited");
  }
  throw std::runtime_error("no echo from the pong process within " + std::to_string(timeout.count()) + " s");
}

/// Measures one payload size: warm-up round trips, then the timed ones.
RttResult measure_size(Pinger& pinger, msk::process::ChildProcess& pong, size_t size, const RttOptions& options) {
  RttResult result;
  MeshPart mesh = mesh_of_size(size);
  result.requested_bytes = size;
  result.size_bytes = cdr_size(mesh);
  const bool large = size >= kLarge;
  const int warmup = large ? options.large_warmup : options.warmup;
  const int samples = large ? options.large_samples : options.samples;
  const auto timeout = std::chrono::milliseconds(large ? 10000 : 2000);
  establish(pinger, mesh, pong, options.match_timeout);
  result.rtt_us.reserve(static_cast<size_t>(samples));
  for (int i = 0; i < warmup + samples;) {
    const double us = pinger.round_trip(mesh, timeout);
    if (us < 0) {
      if (++result.retries > 10 || pong.wait(std::chrono::milliseconds(0)))
        throw std::runtime_error("round trips of " + std::to_string(size) + " B keep timing out");
      continue;  // a lost round trip is re-sent, not counted as a sample
    }
    if (i >= warmup) result.rtt_us.push_back(us);
    ++i;
  }
  return result;
}

/// Echoes the samples of one size until `stop` is set (runs on its own thread of the pong).
void echo_loop(const bus::Participant& participant, size_t size, const std::atomic<bool>& stop,
               std::atomic<uint64_t>& echoed) {
  try {
    bus::Reader<MeshPart> reader(participant, ping_topic(size), rtt_qos());
    bus::Writer<MeshPart> writer(participant, pong_topic(size), rtt_qos());
    // Echo only once the ping side's reader is known, so the first echoes are not lost here.
    if (!wait_matched(writer, [&] { return !stop.load(); }, std::chrono::hours(1))) return;
    // Echo on the delivering (vendor listener) thread, as ddsperf's pong does.
    reader.on_data_inline([&](bus::Received<MeshPart>&& ping) {
      writer.write(ping.data);
      echoed.fetch_add(1, std::memory_order_relaxed);
    });
    while (!stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    reader.on_data_inline({});
  } catch (const std::exception& e) {
    log("pong %zu B: %s", size, e.what());
  }
}

/// One pong process and one ping participant, measuring `sizes` one after the other.
std::vector<RttResult> run_session(const Endpoint& ping, const Endpoint& pong_endpoint, const std::vector<size_t>& sizes,
                                   const RttOptions& options) {
  msk::process::ChildProcess pong(
      msk::process::ChildSpec{.program = msk::process::self_executable(), .args = pong_args(pong_endpoint, sizes)});

  bus::Participant participant(participant_options(ping, "msk-bench-ping"));
  std::vector<std::unique_ptr<Pinger>> pingers;  // all created first: discovery runs in parallel
  for (size_t size : sizes) pingers.push_back(std::make_unique<Pinger>(participant, size));
  auto alive = [&] { return !pong.wait(std::chrono::milliseconds(0)); };
  for (auto& p : pingers)
    if (!wait_matched(p->writer(), alive, options.match_timeout) || !wait_matched(p->reader(), alive, options.match_timeout))
      throw std::runtime_error("ping and pong did not match (pong " + std::string(alive() ? "running" : "exited") + ")");

  std::vector<RttResult> results;
  for (size_t i = 0; i < sizes.size(); ++i) results.push_back(measure_size(*pingers[i], pong, sizes[i], options));
  const int code = pong.terminate();
  if (code != 0) log("pong (%s) exited with code %d", std::string(bus::to_string(pong_endpoint.vendor)).c_str(), code);
  return results;
}

}  // namespace

std::vector<RttResult> run_rtt_pair(const Endpoint& ping, const Endpoint& pong_endpoint, const RttOptions& options) {
  if (options.shared_session) return run_session(ping, pong_endpoint, options.sizes, options);
  std::vector<RttResult> results;
  for (size_t size : options.sizes) results.push_back(run_session(ping, pong_endpoint, {size}, options).front());
  return results;
}

int run_pong(const Endpoint& endpoint, const std::vector<size_t>& sizes, std::chrono::seconds lifetime) {
  const auto deadline = Clock::now() + lifetime;
  bus::Participant participant(participant_options(endpoint, "msk-bench-pong"));
  std::atomic<bool> stop{false};
  std::atomic<uint64_t> echoed{0};
  std::vector<std::thread> threads;
  for (size_t size : sizes) threads.emplace_back(echo_loop, std::cref(participant), size, std::cref(stop), std::ref(echoed));
  while (!stop_requested(std::chrono::milliseconds(500)) && Clock::now() < deadline) {
  }
  stop.store(true);
  for (auto& t : threads) t.join();
  log("pong (%s): echoed %llu samples", std::string(bus::to_string(endpoint.vendor)).c_str(),
      static_cast<unsigned long long>(echoed.load()));
  return 0;
}

}  // namespace bench
