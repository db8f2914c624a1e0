#include "throughput.hpp"

#include "payload.hpp"

#include <bus/errors.hpp>
#include <bus/reader.hpp>
#include <bus/writer.hpp>
#include <process/child_process.hpp>
#include <wire/types.hpp>

#include <stdexcept>
#include <thread>

namespace bench {
namespace {

using Clock = std::chrono::steady_clock;
using msk::process::ChildProcess;
using msk::process::ChildSpec;
using msk::process::self_executable;
using msk::wire::MeshPart;

/// Counts and times the samples of one run on the sink side.
struct Tally {
  int64_t received = 0;
  int64_t warmup_received = 0;
  Clock::time_point first{};
  Clock::time_point last{};
  uint32_t last_seq = 0;
};

}  // namespace

bus::QosSettings throughput_qos(int depth) {
  if (depth > 0) return bus::qos_for(bus::QosProfile::stream, depth);
  return {.reliability = bus::Reliability::reliable, .durability = bus::Durability::volatile_, .history_depth = 0};
}

std::vector<std::string> throughput_args(const ThroughputOptions& o) {
  return {"--vertices", std::to_string(o.vertices), "--count", std::to_string(o.count),
          "--warmup",   std::to_string(o.warmup),   "--depth", std::to_string(o.depth),
          "--rate",     std::to_string(o.rate_hz)};
}

ThroughputResult run_throughput_pair(const Endpoint& source_endpoint, const Endpoint& sink,
                                     const ThroughputOptions& options) {
  std::vector<std::string> args{"source"};
  for (auto part : {endpoint_args(source_endpoint), throughput_args(options)}) args.insert(args.end(), part.begin(), part.end());
  ChildProcess source(ChildSpec{.program = self_executable(), .args = args});

  bus::Participant participant(participant_options(sink, "msk-bench-sink"));
  bus::Reader<MeshPart> reader(participant, kStreamTopic, throughput_qos(options.depth));
  auto alive = [&] { return !source.wait(std::chrono::milliseconds(0)); };
  if (!wait_matched(reader, alive, options.match_timeout))
    throw std::runtime_error("the source did not match (source " + std::string(alive() ? "running" : "exited") + ")");

  const uint32_t final_seq = static_cast<uint32_t>(options.warmup + options.count - 1);
  const size_t floats = options.vertices * 3;
  Tally t;
  // Before the first sample the source may still be discovering us: allow the match timeout.
  auto idle = std::chrono::duration_cast<std::chrono::milliseconds>(options.match_timeout);
  while (auto r = reader.take(idle)) {
    const auto now = Clock::now();
    idle = std::chrono::duration_cast<std::chrono::milliseconds>(options.idle_timeout);
    if (r->data.vertices.size() != floats) throw std::runtime_error("received a mesh of the wrong size");
    const uint32_t seq = r->data.revision;
    if (seq < static_cast<uint32_t>(options.warmup)) {
      ++t.warmup_received;
    } else {
      if (t.received == 0) t.first = now;
      ++t.received;
      t.last = now;
      t.last_seq = seq;
    }
    if (seq == final_seq) break;
  }
  const int code = source.terminate();
  if (code != 0) log("source (%s) exited with code %d", std::string(bus::to_string(source_endpoint.vendor)).c_str(), code);
  if (t.received == 0) throw std::runtime_error("no timed sample arrived (" + std::to_string(t.warmup_received) +
                                                " warm-up samples did)");
  if (t.last_seq != final_seq) log("throughput: the last sample never arrived (stopped after %lld s idle)",
                                   static_cast<long long>(options.idle_timeout.count()));

  ThroughputResult result;
  result.size_bytes = cdr_size(mesh_of_vertices(options.vertices));
  result.received = t.received;
  result.warmup_received = t.warmup_received;
  result.lost = options.count - t.received;
  result.seconds = std::chrono::duration<double>(t.last - t.first).count();
  // n samples span n - 1 inter-arrival gaps from the first timed one to the last.
  result.samples_per_s = result.seconds > 0 ? static_cast<double>(t.received - 1) / result.seconds : 0.0;
  return result;
}

int run_source(const Endpoint& endpoint, const ThroughputOptions& options, std::chrono::seconds lifetime) {
  const auto deadline = Clock::now() + lifetime;
  bus::Participant participant(participant_options(endpoint, "msk-bench-source"));
  bus::Writer<MeshPart> writer(participant, kStreamTopic, throughput_qos(options.depth));
  auto running = [&] { return !stop_requested() && Clock::now() < deadline; };
  if (!wait_matched(writer, running, std::chrono::duration_cast<std::chrono::milliseconds>(options.match_timeout))) {
    if (stop_requested()) return 0;
    log("source: no sink matched");
    return 3;
  }
  MeshPart mesh = mesh_of_vertices(options.vertices);
  const auto period = options.rate_hz > 0 ? std::chrono::duration_cast<Clock::duration>(
                                                std::chrono::duration<double>(1.0 / options.rate_hz))
                                          : Clock::duration::zero();
  auto next = Clock::now();
  int write_errors = 0;
  for (int i = 0; i < options.warmup + options.count; ++i) {
    mesh.revision = static_cast<uint32_t>(i);
    try {
      writer.write(mesh);
    } catch (const bus::BusError& e) {  // e.g. blocked longer than max_blocking_time: a lost sample
      if (++write_errors <= 3) log("source: write %d failed: %s", i, e.what());
    }
    if (period > Clock::duration::zero()) {
      next += period;
      std::this_thread::sleep_until(next);  // pacing of an offered rate, not synchronisation
    }
    if (i % 64 == 0 && stop_requested()) return 0;
  }
  if (write_errors > 0) log("source: %d writes failed", write_errors);
  // Keep the writer for retransmissions until the sink has everything and we are told to go.
  while (!stop_requested(std::chrono::milliseconds(500)))
    if (Clock::now() >= deadline) break;
  return 0;
}

}  // namespace bench
