#pragma once
/// \file Round-trip latency of the bus: ping in this process, pong in a child process
/// that echoes every sample of the ping topic back on the pong topic.
#include "common.hpp"

#include <chrono>
#include <cstddef>
#include <string>
#include <vector>

namespace bench {

/// What the ping side measures.
struct RttOptions {
  std::vector<size_t> sizes;  ///< serialized payload sizes (bytes, distinct; 48 at least)
  int samples = 2000;         ///< timed round trips per size below 1 MB
  int large_samples = 50;     ///< timed round trips per size of 1 MB or more
  int warmup = 100;           ///< untimed round trips per size before the timed ones
  int large_warmup = 5;       ///< the same for sizes of 1 MB or more
  /// true: one pong process and ping participant carry every size in turn (on a topic
  /// pair per size); false: a fresh pong process and ping participant per size.
  bool shared_session = true;
  std::chrono::seconds match_timeout{20};  ///< discovery and first echo, per pair
};

/// The round trips of one payload size.
struct RttResult {
  size_t requested_bytes = 0;  ///< the size asked for (the ddsperf size it is compared with)
  size_t size_bytes = 0;       ///< serialized payload (CDR, no encapsulation header)
  std::vector<double> rtt_us;  ///< one per timed round trip
  int retries = 0;             ///< round trips re-sent after a timeout (start-up not counted)
};

/// The QoS both sides of the ping-pong use: reliable, volatile, keep-last 1 (as ddsperf).
bus::QosSettings rtt_qos();

/// Runs the ping side on `ping` against a pong child started on `pong`, for every size.
/// \throws std::runtime_error (no match, pong died, too many lost round trips), bus::BusError.
std::vector<RttResult> run_rtt_pair(const Endpoint& ping, const Endpoint& pong, const RttOptions& options);

/// The command line of a pong child for `endpoint` and `sizes`.
std::vector<std::string> pong_args(const Endpoint& endpoint, const std::vector<size_t>& sizes);

/// The pong role (a child process): echoes the ping samples of every size (one thread and
/// topic pair per size) until SIGTERM/SIGINT or `lifetime` passes. Returns the exit code.
int run_pong(const Endpoint& endpoint, const std::vector<size_t>& sizes, std::chrono::seconds lifetime);

}  // namespace bench
