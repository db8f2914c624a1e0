// Replay timing: BagWriter on scheduled times -> Player at rate 1 -> a reader on the bus.
#include "replay_bench.hpp"

#include "disk.hpp"
#include "payloads.hpp"
#include "record_bench.hpp"
#include "stats.hpp"

#include <recorder_node/player.hpp>

#include <bus/reader.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <stdexcept>

namespace bench {
namespace {

using Clock = std::chrono::steady_clock;

/// The recorded timeline starts here (ns since the epoch; any fixed value does).
constexpr int64_t kFirstLogTime = 1'700'000'000'000'000'000;

/// Receive times by frame index, filled on the reader's dispatch thread.
class Arrivals {
 public:
  explicit Arrivals(size_t n) : at_ns_(n, -1) {}
  void add(uint64_t frame) {
    const int64_t t = std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
    std::lock_guard lock(mutex_);
    if (frame < at_ns_.size() && at_ns_[frame] < 0) {
      at_ns_[frame] = t;
      ++count_;
    }
    grew_.notify_all();
  }
  /// Waits until every frame arrived or `timeout` passes; the number that arrived.
  size_t wait_all(std::chrono::milliseconds timeout) {
    std::unique_lock lock(mutex_);
    grew_.wait_for(lock, timeout, [&] { return count_ == at_ns_.size(); });
    return count_;
  }
  /// |Δreceive − Δlog_time| in ns for every pair of consecutive frames that both arrived.
  std::vector<double> gap_errors_ns(int64_t period_ns) const {
    std::lock_guard lock(mutex_);
    std::vector<double> errors;
    for (size_t i = 1; i < at_ns_.size(); ++i)
      if (at_ns_[i] >= 0 && at_ns_[i - 1] >= 0)
        errors.push_back(std::abs(static_cast<double>(at_ns_[i] - at_ns_[i - 1] - period_ns)));
    return errors;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable grew_;
  std::vector<int64_t> at_ns_;
  size_t count_ = 0;
};

/// Writes the frames' CDR to `path` at log times kFirstLogTime + i * period; returns the file.
std::filesystem::path write_timeline(const RecorderBenchConfig& c, Rig& rig, const std::string& topic,
                                     int64_t period_ns) {
  std::vector<msk::wire::MarkerFrame> frames;
  for (uint64_t i = 0; i < c.replay_count; ++i) frames.push_back(marker_frame(i, c.frame_markers));
  const auto cdr = serialize_via_bus(rig.source, rig.sink, "bench/recorder/serialize/replay", frames);
  msk::recorder::BagWriter bag(bag_options(c, "replay", mcap::Compression::zstd));
  const uint32_t id = bag.add_stream(bench_stream(topic, bus::type_support<msk::wire::MarkerFrame>().type_name));
  for (uint64_t i = 0; i < cdr.size(); ++i) {
    const int64_t t = kFirstLogTime + static_cast<int64_t>(i) * period_ns;
    bag.write({.stream = id, .receive_ns = t, .source_ns = t, .sequence = static_cast<uint32_t>(i + 1), .cdr = cdr[i]});
  }
  bag.close();
  return bag.files().front();
}

/// One line of the replay bench, in ms.
JsonLine replay_line(const RecorderBenchConfig& c, const std::string& metric, const char* stat, double ns) {
  JsonLine j = recorder_line(metric);
  j.add("value", ns / 1e6).add("unit", "ms").add("stat", stat);
  j.add("writer", bus::to_string(c.writer.vendor)).add("reader", bus::to_string(c.recorder.vendor));
  j.add("samples", c.replay_count).add("rate_hz", c.replay_rate_hz);
  return j;
}

}  // namespace

void run_replay_bench(const RecorderBenchConfig& c, Rig& rig) {
  const std::string topic = "bench/recorder/replay";
  const auto period_ns = static_cast<int64_t>(std::llround(1e9 / c.replay_rate_hz));
  const auto file = write_timeline(c, rig, topic, period_ns);
  // Fresh participants: Fast DDS takes a type in one mode per participant, and `rig` has
  // MarkerFrame typed on the source side and serialized on the sink side, the reverse of here.
  Rig play(c);
  Arrivals arrivals(c.replay_count);
  bus::Reader<msk::wire::MarkerFrame> reader(play.sink, topic, bench_qos());
  reader.on_data([&](bus::Received<msk::wire::MarkerFrame>&& r) { arrivals.add(r.data.header.frame_index); });
  msk::recorder::Player player(play.source, {file},
                               {.rate = 1.0, .wait_for_readers = std::chrono::seconds(10), .readers = 1});
  const msk::recorder::PlayReport report = player.play();
  const size_t received = arrivals.wait_all(std::chrono::seconds(5));
  remove_files({file});
  if (report.unmatched_writers > 0) throw std::runtime_error("replay: the player's writer matched no reader");
  if (received != c.replay_count)
    throw std::runtime_error("replay: the reader got " + std::to_string(received) + " of " +
                             std::to_string(c.replay_count) + " frames");

  const char* note = "Player timing error: write time - scheduled time of each sample (PlayReport)";
  replay_line(c, "replay_timing_error_p50_ms", "p50", report.timing_error_p50_ns).add("note", note).emit();
  replay_line(c, "replay_timing_error_p99_ms", "p99", report.timing_error_p99_ns)
      .add("target_ms", 1.0)
      .add("meets_target", report.timing_error_p99_ns <= 1e6)
      .add("published", report.published)
      .add("seconds", report.seconds)
      .add("note", note)
      .emit();
  replay_line(c, "replay_timing_error_max_ms", "max", report.timing_error_max_ns).add("note", note).emit();

  const std::vector<double> gaps = arrivals.gap_errors_ns(period_ns);
  replay_line(c, "replay_receive_gap_error_p99_ms", "p99", quantile(gaps, 0.99))
      .add("p50_ms", median(gaps) / 1e6)
      .add("max_ms", gaps.empty() ? 0.0 : *std::max_element(gaps.begin(), gaps.end()) / 1e6)
      .add("received", static_cast<uint64_t>(received))
      .add("note",
           "|receive gap - recorded gap| of consecutive frames, receive time taken in the reader's "
           "on_data callback (its dispatch thread, steady clock)")
      .emit();
}

}  // namespace bench
