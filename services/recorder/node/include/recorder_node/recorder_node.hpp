#pragma once
/// \file The recorder on the bus: discovers topics as they appear, takes their samples as
/// serialized CDR (untyped readers, keep-all), and writes them to MCAP on its own thread.
#include <recorder/bag_writer.hpp>
#include <recorder/topic_selection.hpp>

#include <bus/participant.hpp>
#include <bus/topics.hpp>

#include <chrono>
#include <functional>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace msk::recorder {

/// The recorder's own topics (bus/topics.hpp).
namespace topics {
inline constexpr const char* control = bus::topics::recorder_control;  ///< RecorderCommand (in)
using bus::topics::status;                                             ///< ServiceStatus (out)
}  // namespace topics

/// How a recorder runs. Built with designated initialisers.
struct RecorderOptions {
  std::string name = "msk-bag";  ///< the key of the commands it obeys on recorder/control
  TopicSelectionOptions topics;  ///< which topics (default: all); the control topic is never recorded
  BagOptions bag;
  /// > 0: snapshot mode: keep this much of the newest samples in memory and write a file only
  /// on a "snapshot" command (or snapshot()).
  std::chrono::nanoseconds snapshot_window{0};
  bool start_paused = false;  ///< record nothing until "start"/"resume"
  std::chrono::milliseconds discovery_period{100};
  std::chrono::milliseconds flush_period{1000};  ///< the open chunk reaches the disk at least this often
  uint64_t max_queue_bytes = 4ull << 30;  ///< samples waiting for the disk; beyond it samples are dropped (counted)
  /// Topics that must each have a reader matched with a writer before the status says ready
  /// (starting until then), so a source started after the recorder is ready loses nothing of
  /// their volatile streams.
  std::vector<std::string> ready_when_matched;
  bool control = true;                    ///< obey recorder/control
  bool publish_status = true;             ///< publish status/services once a second
  /// Stamps each sample's log time (MCAP log_time; the snapshot window ages samples by it),
  /// in ns since the Unix epoch, when the recorder takes it from the bus. Empty: the system
  /// clock (bus::now_ns). A test gives a clock it moves to age a window without sleeping.
  std::function<int64_t()> log_clock;
};

/// What a recorder has done so far.
struct RecorderCounters {
  uint64_t topics = 0;           ///< topics with a reader
  uint64_t streams = 0;          ///< (topic, writer) pairs seen
  uint64_t matched_writers = 0;  ///< writers the readers are matched with, over all topics
  uint64_t received = 0;         ///< samples taken from the bus
  uint64_t written = 0;          ///< samples handed to the file (or the snapshot window)
  uint64_t skipped_paused = 0;
  uint64_t dropped = 0;  ///< queue full (disk too slow): samples not recorded
  uint64_t queue_bytes = 0;
  uint64_t bytes_on_disk = 0;
  uint64_t snapshots = 0;
  uint64_t commands = 0;
  uint64_t scene_messages = 0;  ///< with BagOptions::foxglove_scene
  uint64_t scene_failures = 0;  ///< samples no scene could be made of (logged once)
  bool paused = false;
  bool stopped = false;
  std::map<std::string, uint64_t> samples_by_topic;  ///< samples taken per topic, over its writers
};

/// Makes every thread of this process allocate from one malloc arena. A recorder's bus
/// thread allocates each sample's buffer and its disk thread frees it; with an arena per
/// thread, glibc grows the bus thread's arena a page at a time with an mprotect each (no top
/// pad outside the main arena), and once a backlog builds those calls (and the page faults
/// they hold up) made the recorder slower than its writers, so the backlog only grew. Call it
/// first in a recorder process's main, before any thread starts.
void share_one_malloc_arena() noexcept;

/// A running recorder. Valid once constructed (its threads run until stop() or destruction).
class Recorder {
 public:
  /// Opens the first file (unless in snapshot mode) and starts discovering.
  /// \throws RecorderError, mcap::IoError, bus errors.
  Recorder(const bus::Participant& participant, RecorderOptions options);
  ~Recorder();  ///< stop()
  Recorder(const Recorder&) = delete;
  Recorder& operator=(const Recorder&) = delete;

  void pause();
  void resume();
  /// Closes the current file and goes on in the next (takes effect after the samples already taken).
  void split();
  /// Snapshot mode: writes the window to `path` (empty: `<stem>_snapshot_<k>.mcap`).
  void snapshot(const std::string& path = {});
  /// Writes every sample taken so far, closes the file and ends the threads. Idempotent.
  /// \throws nothing; a write error is kept in error().
  void stop();

  RecorderCounters counters() const;
  /// The files written so far (snapshots included).
  std::vector<std::filesystem::path> files() const;
  /// The error that ended the recording (e.g. disk full), if one did.
  std::optional<std::string> error() const;
  /// Waits until `n` samples were handed to the file; false on timeout or when stopped short.
  bool wait_for_written(uint64_t n, std::chrono::milliseconds timeout) const;
  /// Waits until readers exist for `n` topics; false on timeout.
  bool wait_for_topics(uint64_t n, std::chrono::milliseconds timeout) const;

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace msk::recorder
