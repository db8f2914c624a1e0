#pragma once
/// \file What every benchmark role shares: where its participant lives, logging to stderr,
/// and how a child role learns that it should stop.
#include <bus/participant.hpp>
#include <bus/qos.hpp>
#include <bus/vendor.hpp>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace bench {

/// Topics of the benchmark (each sub-benchmark runs in its own partition). Each round-trip
/// size has its own pair of topics, as each topic of the pipeline carries one kind of sample.
inline constexpr const char* kStreamTopic = "bench/throughput/mesh";
/// The ping topic for payloads of `size` bytes.
inline std::string ping_topic(size_t size) { return "bench/rtt/ping/" + std::to_string(size); }
/// The pong (echo) topic for payloads of `size` bytes.
inline std::string pong_topic(size_t size) { return "bench/rtt/pong/" + std::to_string(size); }

/// Where one side of a sub-benchmark runs.
struct Endpoint {
  bus::Vendor vendor = bus::Vendor::cyclone;
  uint32_t domain = 0;
  std::string partition;   ///< isolates one sub-benchmark from the others on the domain
  std::string deploy_dir;  ///< holds cyclonedds/loopback.xml and fastdds/loopback.xml
  std::string security;    ///< DDS Security identity folder (msk-security); empty: plain
};

/// The loopback-only config file of `vendor` under `deploy_dir`.
std::string loopback_config(const std::string& deploy_dir, bus::Vendor vendor);

/// Participant options for `endpoint`, named `name` in discovery.
bus::ParticipantOptions participant_options(const Endpoint& endpoint, const std::string& name);

/// `options` with lossless frame streams (keep-all; a slow reader slows the writer).
inline bus::ParticipantOptions lossless(bus::ParticipantOptions options) {
  options.streams.mode = bus::StreamMode::lossless;
  return options;
}

/// The command-line options that recreate `endpoint` in a child role.
std::vector<std::string> endpoint_args(const Endpoint& endpoint);

/// Prints a diagnostic line to stderr, prefixed with the program name and pid.
void log(const char* format, ...) __attribute__((format(printf, 1, 2)));

/// Blocks SIGTERM and SIGINT in the calling thread and every thread it creates afterwards,
/// so that stop_requested() can collect them. Call first thing in a child role.
void block_stop_signals();

/// The real datasets: $MSK_DATA_ROOT when set and not empty, else <repo>/../shared/data.
std::filesystem::path default_data_root(const std::filesystem::path& repo);

/// Waits up to `wait` for SIGTERM/SIGINT (blocked by block_stop_signals); true once one came.
bool stop_requested(std::chrono::milliseconds wait = std::chrono::milliseconds(0));

/// Waits until `count()` reaches 1 or `timeout` passes, giving up early when `alive()` turns
/// false (the peer process exited). Used with Writer/Reader::wait_for_matched.
template <class Entity, class Alive>
bool wait_matched(const Entity& entity, Alive&& alive, std::chrono::milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (entity.wait_for_matched(1, std::chrono::milliseconds(250))) return true;
    if (!alive()) return false;
  }
  return false;
}

}  // namespace bench
