#pragma once
/// \file The recorder's private state: the bus thread (discovery, taking, control, status)
/// and the disk thread (file or snapshot window), joined by the sample queue.
#include <recorder_node/recorder_node.hpp>
#include <recorder_node/sample_queue.hpp>
#include <recorder_node/topic_readers.hpp>

#include <recorder/snapshot_buffer.hpp>

#include <bus/reader.hpp>
#include <bus/writer.hpp>
#include <runtime/reader_matches.hpp>
#include <runtime/status.hpp>
#include <wire/types.hpp>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <thread>

namespace msk::recorder {

struct Recorder::State {
  State(const bus::Participant& p, RecorderOptions o)
      : participant(p),
        options(std::move(o)),
        queue(options.max_queue_bytes),
        control_participant(own_participant(p, options)),
        readers(p, TopicSelection(options.topics), {topics::control}, own_prefixes(), options.log_clock),
        paused(options.start_paused) {
    if (options.snapshot_window.count() > 0)
      window = std::make_unique<SnapshotBuffer>(options.snapshot_window);
    else
      bag = std::make_unique<BagWriter>(options.bag);
    if (options.control)
      control = std::make_unique<bus::Reader<wire::RecorderCommand>>(
          *control_participant, topics::control, bus::keep_all(bus::qos_for(bus::QosProfile::stream)));
    if (options.publish_status) {
      status = std::make_unique<runtime::StatusPublisher>(*control_participant, "recorder");
      matches = std::make_unique<runtime::ReaderMatchReporter>(*control_participant, status->service());
      readers.report_matches_to(matches.get());
      // msk-bag control sends its command once this reader has matched it.
      if (control) matches->watch(*control);
    }
  }

  /// Control and status go through a participant of their own: a Fast DDS participant
  /// handles a type either typed or serialized, and the recorder records those types too.
  static std::unique_ptr<bus::Participant> own_participant(const bus::Participant& p, const RecorderOptions& o) {
    if (!o.control && !o.publish_status) return nullptr;
    bus::ParticipantOptions own = p.options();
    own.name += "-control";
    return std::make_unique<bus::Participant>(own);
  }
  /// The recorder does not record its own status.
  std::set<std::array<uint8_t, 12>> own_prefixes() const {
    if (!control_participant) return {};
    return {control_participant->guid_prefix()};
  }

  // ---- bus thread ----
  void bus_loop();
  void handle_commands();
  void publish_status();
  // ---- disk thread ----
  void disk_loop();
  /// Writes `s` (to the file or the window); a buffer the file is done with goes to `spares`.
  void write_sample(RecordedSample&& s, std::vector<SpareBuffer>& spares);
  /// Adds the buffers the file is done with (BagWriter::write_owned) to `spares`.
  void collect_released(std::vector<SpareBuffer>& spares);
  /// Publishes the disk figures and wakes the waiters on `written`.
  void notify_progress();
  /// Wakes the waiters on `progress` (wait_for_written, wait_for_topics); from any thread.
  void wake_waiters();
  void act(const DiskCommand& c);
  void add_new_streams(BagWriter& b) const;
  void fail(const std::string& message);

  const bus::Participant& participant;
  RecorderOptions options;
  SampleQueue queue;
  std::unique_ptr<bus::Participant> control_participant;  // before readers: they leave its writers out
  TopicReaders readers;
  std::unique_ptr<bus::Reader<wire::RecorderCommand>> control;
  std::unique_ptr<runtime::StatusPublisher> status;
  std::unique_ptr<runtime::ReaderMatchReporter> matches;  // after readers: gone before them
  std::unique_ptr<BagWriter> bag;          // disk thread (after construction)
  std::unique_ptr<SnapshotBuffer> window;  // disk thread
  size_t snapshot_count = 0;               // disk thread
  std::vector<mcap::Payload> released;     // disk thread; kept for its capacity

  std::atomic<bool> stopping{false};
  std::atomic<bool> bus_done{false};  // the bus thread has pushed its last sample
  std::atomic<bool> disk_done{false};
  std::atomic<bool> paused;
  std::atomic<uint64_t> received{0}, written{0}, skipped{0}, dropped{0}, commands{0}, snapshots{0}, disk_bytes{0},
      scene_messages{0}, scene_failures{0};
  mutable std::mutex mutex;  // error, files; and the condition below
  mutable std::condition_variable progress;
  std::optional<std::string> error;
  std::vector<std::filesystem::path> files;
  std::thread bus_thread, disk_thread;
};

}  // namespace msk::recorder
