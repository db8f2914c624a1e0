// Recording throughput through the bus: a reliable keep-all writer -> the Recorder.
#include "disk.hpp"
#include "record_bench.hpp"

#include <algorithm>
#include <chrono>
#include <stdexcept>
#include <thread>

namespace bench {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point start) { return std::chrono::duration<double>(Clock::now() - start).count(); }

/// Waits until `recorder` has written `n` samples, noting the fullest its queue got; throws
/// when nothing is written for `stall`.
uint64_t wait_written(const msk::recorder::Recorder& recorder, uint64_t n, std::chrono::seconds stall) {
  uint64_t peak = 0, last = 0;
  auto last_progress = Clock::now();
  while (!recorder.wait_for_written(n, std::chrono::milliseconds(100))) {
    const auto k = recorder.counters();
    peak = std::max(peak, k.queue_bytes);
    if (k.written != last) {
      last = k.written;
      last_progress = Clock::now();
    } else if (Clock::now() - last_progress > stall || k.stopped) {
      throw std::runtime_error("the recorder stalled at " + std::to_string(k.written) + " of " + std::to_string(n) +
                               " samples written (received " + std::to_string(k.received) + ", dropped " +
                               std::to_string(k.dropped) + ")" + (recorder.error() ? ": " + *recorder.error() : ""));
    }
  }
  return std::max(peak, recorder.counters().queue_bytes);
}

/// The recorder of one case: only `topic`, no control or status topics.
msk::recorder::RecorderOptions recorder_options(const std::string& topic, const msk::recorder::BagOptions& o) {
  return {.topics = {.topics = {topic}}, .bag = o, .control = false, .publish_status = false};
}

}  // namespace

template <class T>
RecordFigures record_through_bus(Rig& rig, const Workload<T>& w, const std::string& topic,
                                 const msk::recorder::BagOptions& o) {
  const auto match_timeout = std::chrono::seconds(10);
  msk::recorder::Recorder recorder(rig.sink, recorder_options(topic, o));
  bus::Writer<T> writer(rig.source, topic, bench_qos());
  if (!recorder.wait_for_topics(1, match_timeout) || !writer.wait_for_matched(1, match_timeout))
    throw std::runtime_error(topic + ": the recorder did not match the writer");
  // Matched on the reader's side too: a volatile reader drops samples from a writer it has not
  // matched yet, even when the writer already counts it.
  const auto until = Clock::now() + match_timeout;
  while (recorder.counters().matched_writers < 1) {
    if (Clock::now() > until) throw std::runtime_error(topic + ": the recorder's reader did not match the writer");
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  std::vector<T> samples = w.samples;
  RecordFigures f;
  const auto start = Clock::now();
  for (uint64_t i = 0; i < w.count; ++i) {
    T& s = samples[i % samples.size()];
    s.header.frame_index = i;
    writer.write(s);
    f.payload_bytes += w.cdr[i % w.cdr.size()].size();
  }
  f.write_seconds = since(start);
  f.queue_peak_bytes = wait_written(recorder, w.count, std::chrono::seconds(15));
  recorder.stop();
  f.unsynced_seconds = since(start);
  const auto files = recorder.files();
  sync_files(files);
  f.seconds = since(start);
  f.counters = recorder.counters();
  if (const auto e = recorder.error()) throw std::runtime_error(topic + ": " + *e);
  f.messages = f.counters->written;
  f.file_bytes = total_size(files);
  remove_files(files);
  return f;
}

template RecordFigures record_through_bus(Rig&, const Workload<msk::wire::DeformedMesh>&, const std::string&,
                                          const msk::recorder::BagOptions&);
template RecordFigures record_through_bus(Rig&, const Workload<msk::wire::MarkerFrame>&, const std::string&,
                                          const msk::recorder::BagOptions&);

}  // namespace bench
