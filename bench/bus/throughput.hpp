#pragma once
/// \file Sustained one-way throughput of large meshes: a source child process writes as
/// fast as the bus lets it; this process reads, counts and times what arrives. With the
/// default keep-all history reliable delivery is flow-controlled and nothing may be lost;
/// with keep-last N a reader that falls behind loses the samples overwritten in its history.
#include "common.hpp"

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace bench {

/// What the source writes and how the sink reads.
struct ThroughputOptions {
  size_t vertices = 45000;  ///< mesh size (3 floats per vertex): 45K vertices is ~540 KB
  int count = 1000;         ///< timed samples
  int warmup = 50;          ///< samples written before the timed ones (start-up effects)
  int depth = 0;            ///< keep-last depth of writer and reader; 0: keep-all (nothing may be lost)
  double rate_hz = 0;       ///< write rate; 0: as fast as the writer accepts
  std::chrono::seconds match_timeout{20};
  std::chrono::seconds idle_timeout{5};  ///< the sink gives up after this long without data
};

/// What the sink saw.
struct ThroughputResult {
  size_t size_bytes = 0;       ///< serialized payload of one sample
  double samples_per_s = 0;    ///< timed samples received per second of receiving
  int64_t received = 0;        ///< timed samples received
  int64_t lost = 0;            ///< timed samples written but never received
  int64_t warmup_received = 0; ///< warm-up samples received (not timed)
  double seconds = 0;          ///< from the first to the last timed sample received
};

/// The QoS of the stream: reliable, volatile, keep-last `depth` (QosProfile::stream), or
/// keep-all when `depth` is 0.
bus::QosSettings throughput_qos(int depth);

/// Starts a source child on `source`, reads on `sink` in this process.
/// \throws std::runtime_error (no match, source died, nothing received), bus::BusError.
ThroughputResult run_throughput_pair(const Endpoint& source, const Endpoint& sink, const ThroughputOptions& options);

/// The source role (a child process): writes warmup + count meshes, then keeps the writer
/// alive (for repairs) until SIGTERM/SIGINT or `lifetime`. Returns the exit code.
int run_source(const Endpoint& endpoint, const ThroughputOptions& options, std::chrono::seconds lifetime);

/// The command-line options that pass `options` to a source child.
std::vector<std::string> throughput_args(const ThroughputOptions& options);

}  // namespace bench
