#pragma once
/// \file The recorder's side of the bus: one untyped keep-all reader per selected topic,
/// created as the topic's writers are discovered, and the streams (topic, writer) seen.
#include <recorder_node/sample_queue.hpp>

#include <recorder/bag_writer.hpp>
#include <recorder/stream.hpp>
#include <recorder/topic_selection.hpp>

#include <bus/participant.hpp>
#include <bus/untyped.hpp>
#include <bus/waitset.hpp>

#include <array>
#include <atomic>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <tuple>
#include <utility>
#include <vector>

namespace msk::runtime {
class ReaderMatchReporter;
}

namespace msk::recorder {

/// Readers of the selected topics. Used from one thread (the recorder's bus thread),
/// except for the stream table, which is shared with the disk thread.
class TopicReaders {
 public:
  /// `never` lists topics that are not recorded whatever the selection says (the control topic);
  /// `own` the GUID prefixes of participants whose writers are not recorded (the recorder's own).
  /// `log_clock` stamps each sample's log time when it is taken (ns since the Unix epoch;
  /// empty: bus::now_ns).
  TopicReaders(const bus::Participant& participant, TopicSelection selection, std::set<std::string> never,
               std::set<std::array<uint8_t, 12>> own = {}, std::function<int64_t()> log_clock = {});

  /// Creates readers for selected topics whose writers appeared since the last call. A
  /// topic whose type is not in the wire contract is reported once through `on_note`.
  void discover(const std::function<void(const std::string&)>& on_note);
  /// Has `reporter` tell on status/matches which writers each reader created from now on has
  /// matched (null: none). The reporter must be destroyed before these readers.
  void report_matches_to(runtime::ReaderMatchReporter* reporter) noexcept { matches_ = reporter; }
  /// Takes the waiting samples of every reader, reader by reader, each reader's in its
  /// writers' order, handing them to `on_batch` a few at a time (cleared after each call);
  /// returns how many. A reader's backlog is taken a few thousand samples (or megabytes) at a
  /// time; more_waiting() then tells that it was left for the next call. A sample's sequence
  /// is the writer's DDS sequence number when the vendor tells it, else the stream's own count
  /// from 1. `spares` (consumed) are written samples' buffers: taken into again, so a sample's
  /// bytes land in memory already faulted in.
  size_t take_all(std::vector<SpareBuffer>& spares, const std::function<void(std::vector<RecordedSample>&)>& on_batch);
  /// Whether the last take_all left samples of a backlog in a reader.
  bool more_waiting() const noexcept { return more_waiting_; }
  /// Waits until a reader may have data or `timeout` passes.
  bool wait(std::chrono::milliseconds timeout) { return waitset_.wait(timeout); }

  /// Samples taken so far per topic, over its writers (thread-safe).
  std::map<std::string, uint64_t> samples_by_topic() const;
  /// Topics with a reader (thread-safe).
  size_t topics() const noexcept { return topic_count_; }
  /// Writers matched by the readers, summed over topics (thread-safe: polled by other threads).
  size_t matched_writers() const;
  /// Writers matched by the reader of `topic` (0 without one; thread-safe).
  size_t matched_writers(const std::string& topic) const;
  /// The streams seen so far (thread-safe copy of one).
  StreamInfo stream(uint32_t id) const;
  size_t streams() const;

 private:
  /// A sample as taken, before it is put in its writer's order.
  struct Taken {
    std::vector<std::byte> cdr;
    bus::SampleInfo info;
  };
  struct TopicReader {
    std::string topic, type_name;
    bus::QosSettings qos;
    std::unique_ptr<bus::UntypedReader> reader;
    std::vector<std::pair<std::array<uint8_t, 16>, uint32_t>> stream_of_writer;  // bus thread's cache
    std::vector<std::vector<std::byte>> spares;                                  // buffers to take into
    uint64_t spare_bytes = 0;                                                    // their capacity
    std::vector<Taken> taken;                                                    // kept for its capacity
  };
  /// The sample's stream (made on its writer's first sample) and the sample's count in it;
  /// streams_mutex_ held.
  std::pair<uint32_t, uint32_t> count_sample_locked(TopicReader& reader, const bus::SampleInfo& info);
  /// Takes what `r` holds into r.taken (in its writers' order); returns how many.
  size_t take_reader(TopicReader& r);
  uint32_t add_stream_locked(const TopicReader& reader, const bus::SampleInfo& info);  // streams_mutex_ held

  const bus::Participant& participant_;
  TopicSelection selection_;
  std::set<std::string> never_;
  std::set<std::array<uint8_t, 12>> own_;
  std::function<int64_t()> log_clock_;
  bool is_own(const bus::WriterGuid& w) const;
  mutable std::mutex readers_mutex_;  // readers_ is appended by the bus thread, polled by others
  std::vector<std::unique_ptr<TopicReader>> readers_;
  std::atomic<size_t> topic_count_{0};
  std::set<std::string> handled_;                         // topics with a reader or reported unrecordable
  std::map<std::string, bus::DiscoveredWriter> writers_;  // by GUID text, as last discovered
  bus::WaitSet waitset_;
  runtime::ReaderMatchReporter* matches_ = nullptr;
  bool more_waiting_ = false;          // bus thread
  std::vector<RecordedSample> batch_;  // bus thread; kept for its capacity
  mutable std::mutex streams_mutex_;
  std::vector<StreamInfo> streams_;
  std::vector<uint32_t> counts_;            // samples per stream (under streams_mutex_)
  std::vector<uint32_t> reader_of_stream_;  // index in readers_ (under streams_mutex_)
  std::map<std::tuple<std::string, std::array<uint8_t, 16>>, uint32_t> stream_ids_;
};

}  // namespace msk::recorder
