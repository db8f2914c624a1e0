#include <recorder_node/player.hpp>

#include <recorder/scene.hpp>

#include <recorder/recording.hpp>

#include <bus/errors.hpp>
#include <bus/untyped.hpp>

#include <algorithm>
#include <cmath>
#include <thread>
#include <tuple>

namespace msk::recorder {
namespace {

using Clock = std::chrono::steady_clock;
using StreamKey = std::tuple<std::string, std::string, std::array<uint8_t, 16>>;

StreamKey key_of(const StreamInfo& s) { return {s.topic, s.type_name, s.writer.bytes}; }

/// Sleeps until shortly before `due`, then spins: sleep alone overshoots by the scheduler's
/// slack (50 us and more), spinning alone burns a core for the whole recording.
void sleep_then_spin_until(Clock::time_point due) {
  constexpr auto spin = std::chrono::microseconds(300);
  if (Clock::now() + spin < due) std::this_thread::sleep_until(due - spin);
  while (Clock::now() < due) {
  }
}

double percentile(std::vector<double>& v, double p) {
  if (v.empty()) return 0;
  const auto k = static_cast<size_t>(
      std::min<double>(static_cast<double>(v.size() - 1), std::ceil(p * static_cast<double>(v.size())) - 1));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

}  // namespace

struct Player::State {
  const bus::Participant& participant;
  std::vector<std::filesystem::path> files;
  PlayOptions options;
  TopicSelection selection;
  RecordingExtent extent;
  std::map<StreamKey, size_t> writer_of;
  std::vector<std::unique_ptr<bus::UntypedWriter>> writers;
  std::vector<bool> transient_local;

  int64_t window_start() const { return extent.start_ns + options.start_offset.count(); }
  int64_t window_end() const {
    return options.end_offset ? extent.start_ns + options.end_offset->count() : extent.end_ns;
  }
  /// The writer of a sample's stream, or -1 when its topic is not played. `cache` is per reading.
  long writer_for(const PlaybackSample& s, std::vector<long>& cache) const {
    if (s.stream_id >= cache.size()) cache.resize(s.stream_id + 1, -2);
    long& w = cache[s.stream_id];
    if (w == -2) {
      const auto it = writer_of.find(key_of(*s.stream));
      w = it == writer_of.end() ? -1 : static_cast<long>(it->second);
    }
    return w;
  }
  /// Publishes the model first; returns the index (in reading order) of the first timed sample
  /// and counts the samples published in `published`.
  uint64_t publish_transient_local_first(uint64_t& published);
  /// Writes one recorded sample; a sample the bus refuses (not valid CDR for its type) is
  /// counted and named, and the playback goes on.
  bool publish(size_t writer, const PlaybackSample& s) {
    try {
      writers[writer]->write(s.message->data, bus::now_ns());
      return true;
    } catch (const bus::SampleError& e) {
      if (bad_samples++ == 0)
        first_bad = "topic '" + s.stream->topic + "', sample at log time " + std::to_string(s.message->log_time) +
                    " ns (sequence " + std::to_string(s.message->sequence) + "): " + e.what();
      return false;
    }
  }
  uint64_t bad_samples = 0;
  std::string first_bad;
  uint64_t play_window(const std::atomic<bool>* stop, uint64_t skip_before, std::vector<double>& errors);
};

Player::Player(const bus::Participant& participant, std::vector<std::filesystem::path> files,
               const PlayOptions& options)
    : s_(std::make_unique<State>(State{.participant = participant,
                                       .files = std::move(files),
                                       .options = options,
                                       .selection = TopicSelection(options.topics)})) {
  auto& s = *s_;
  if (!(s.options.rate > 0) || !std::isfinite(s.options.rate))
    throw RecorderError("the playback rate must be a positive number, not " + std::to_string(s.options.rate));
  if (s.options.start_offset.count() < 0) throw RecorderError("the start offset must not be negative");
  if (s.options.end_offset && *s.options.end_offset < s.options.start_offset)
    throw RecorderError("the end offset lies before the start offset");
  s.extent = describe_recording(s.files);
  for (const StreamInfo& stream : s.extent.streams) {
    // The scene channels are pictures of the recorded topics for Foxglove, not bus topics.
    if (!s.selection.matches(stream.topic) || scene_schema(stream.type_name)) continue;
    const auto remapped = s.options.remap.find(stream.topic);
    const std::string topic = remapped == s.options.remap.end() ? stream.topic : remapped->second;
    s.writer_of.emplace(key_of(stream), s.writers.size());
    s.writers.push_back(
        std::make_unique<bus::UntypedWriter>(participant, topic, stream.type_name, playback_qos(stream)));
    s.transient_local.push_back(stream.qos.durability == bus::Durability::transient_local);
  }
  if (s.writers.empty()) throw RecorderError("nothing to play: no recorded stream is selected");
}

Player::~Player() = default;

uint64_t Player::State::publish_transient_local_first(uint64_t& published) {
  // Every transient-local sample recorded before the first timed (volatile) sample of the
  // window: the model a late joiner must get before the frames that need it.
  uint64_t index = 0, first_timed = 0;
  std::vector<long> cache;
  read_recording(files, [&](const PlaybackSample& s) {
    const long w = writer_for(s, cache);
    const auto t = static_cast<int64_t>(s.message->log_time);
    if (w >= 0 && transient_local[static_cast<size_t>(w)] && t <= window_end()) {
      if (publish(static_cast<size_t>(w), s)) ++published;
    } else if (w >= 0 && t >= window_start()) {
      first_timed = index;
      return false;
    }
    first_timed = ++index;
    return true;
  });
  return first_timed;
}

uint64_t Player::State::play_window(const std::atomic<bool>* stop, uint64_t skip_before, std::vector<double>& errors) {
  const int64_t from = window_start(), to = window_end();
  const timing::Clock now = timing::or_steady(options.clock.now);
  const auto& wait = options.clock.wait_until;
  std::optional<Clock::time_point> start;  // set at the first timed sample, after the files are open
  uint64_t index = 0, published = 0;
  std::vector<long> cache;
  read_recording(files, [&](const PlaybackSample& s) {
    if (stop && *stop) return false;
    const uint64_t i = index++;
    const long w = writer_for(s, cache);
    const auto t = static_cast<int64_t>(s.message->log_time);
    if (w < 0 || t < from) return true;
    if (t > to) return true;  // later files may still hold earlier samples of other streams
    if (transient_local[static_cast<size_t>(w)] && i < skip_before) return true;
    Clock::time_point due = now();
    if (!options.as_fast_as_possible) {
      const auto offset = std::chrono::nanoseconds(static_cast<int64_t>(static_cast<double>(t - from) / options.rate));
      if (!start) start = due - offset;
      due = *start + offset;
      if (wait)
        wait(due);
      else
        sleep_then_spin_until(due);
    }
    const auto sent = now();
    if (!publish(static_cast<size_t>(w), s)) return true;
    if (!options.as_fast_as_possible) errors.push_back(static_cast<double>((sent - due).count()));
    ++published;
    return true;
  });
  return published;
}

PlayReport Player::play(const std::atomic<bool>* stop) {
  auto& s = *s_;
  PlayReport report{.writers = s.writers.size()};
  // The model first, so the services can start on it while the player waits for them.
  const uint64_t skip_before = s.publish_transient_local_first(report.transient_local_first);
  if (s.options.wait_for_readers.count() > 0) {
    // One deadline for all writers: a topic nobody reads must not hold the others up once per
    // writer.
    const auto deadline = Clock::now() + s.options.wait_for_readers;
    for (const auto& w : s.writers) {
      const auto left = std::max(std::chrono::milliseconds(0),
                                 std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()));
      if (!w->wait_for_matched(s.options.readers, left)) ++report.unmatched_writers;
    }
  }
  if (s.options.settle.count() > 0) std::this_thread::sleep_for(s.options.settle);
  report.published = report.transient_local_first;
  std::vector<double> errors;
  const auto begin = Clock::now();
  do {
    report.published += s.play_window(stop, skip_before, errors);
    ++report.loops;
  } while (s.options.loop && !(stop && *stop));
  report.seconds = std::chrono::duration<double>(Clock::now() - begin).count();
  // The last samples reach every reliable reader before the writers go away.
  for (const auto& w : s.writers) w->wait_for_acknowledgments(std::chrono::seconds(2));
  report.bad_samples = s.bad_samples;
  report.first_bad_sample = s.first_bad;
  report.timing_error_p50_ns = percentile(errors, 0.5);
  report.timing_error_p99_ns = percentile(errors, 0.99);
  report.timing_error_max_ns = errors.empty() ? 0 : *std::max_element(errors.begin(), errors.end());
  return report;
}

}  // namespace msk::recorder
