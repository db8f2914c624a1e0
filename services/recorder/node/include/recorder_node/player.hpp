#pragma once
/// \file Playing a recording back onto a domain: one untyped writer per recorded stream
/// (so every original writer's samples keep their count and order), the recorded QoS, the
/// payloads byte for byte, on the recorded timing scaled by a rate, or as fast as possible.
#include <recorder/topic_selection.hpp>

#include <bus/participant.hpp>
#include <timing/clock.hpp>

#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace msk::recorder {

/// The time the timed samples go out by: what time it is, and a wait until a time point.
struct PlaybackClock {
  timing::Clock now;  ///< empty: the steady clock
  /// Returns at `due` or just after it. Empty: sleeps until shortly before `due` and spins the
  /// rest (a sleep alone overshoots by the scheduler's slack, 50 us and more). A test gives a
  /// clock that jumps to `due`, to check the schedule without waiting it out.
  std::function<void(timing::TimePoint due)> wait_until;
};

/// How a recording is played. Built with designated initialisers.
struct PlayOptions {
  double rate = 1.0;                                   ///< 2: twice as fast; must be > 0
  bool as_fast_as_possible = false;                    ///< no waiting between samples
  bool loop = false;                                   ///< play again from the window start until stopped
  std::chrono::nanoseconds start_offset{0};            ///< skip this much of the recording's start
  std::optional<std::chrono::nanoseconds> end_offset;  ///< stop this far from the recording's start
  TopicSelectionOptions topics;                        ///< which recorded topics to play (default: all)
  std::map<std::string, std::string> remap;            ///< recorded topic -> topic to publish on
  /// After publishing the transient-local samples and before the timed part, wait up to this
  /// long (for all writers together) until every writer has matched `readers` readers.
  std::chrono::milliseconds wait_for_readers{0};
  size_t readers = 1;
  /// Then wait this long more, so the stages downstream of those readers match each other too
  /// (a volatile reader misses what was written before it matched).
  std::chrono::milliseconds settle{0};
  /// Paces the timed samples: sample i goes out at first + (log_time_i - window start) / rate,
  /// `first` being the time of the first one.
  PlaybackClock clock;
};

/// What a playback did. Timing errors are (actual write time - scheduled time) of the timed
/// samples, in nanoseconds.
struct PlayReport {
  uint64_t published = 0;
  uint64_t transient_local_first = 0;  ///< model samples published before the timed part
  uint64_t loops = 0;
  uint64_t writers = 0;
  uint64_t unmatched_writers = 0;  ///< writers that had no reader when playing began
  uint64_t bad_samples = 0;        ///< recorded samples the bus refused (skipped; the others were played)
  std::string first_bad_sample;    ///< which one was refused first, and why
  double timing_error_p50_ns = 0, timing_error_p99_ns = 0, timing_error_max_ns = 0;
  double seconds = 0;  ///< wall time of the timed part
};

/// Plays the recording made of `files` (see recording_files()).
class Player {
 public:
  /// Reads the recording's streams and creates a writer for each selected one.
  /// \throws RecorderError (bad option, nothing to play), mcap::IoError, mcap::FormatError, bus errors.
  Player(const bus::Participant& participant, std::vector<std::filesystem::path> files, const PlayOptions& options);
  ~Player();
  Player(const Player&) = delete;
  Player& operator=(const Player&) = delete;

  /// Plays until the end (or, looping, until `stop` becomes true). Blocks.
  PlayReport play(const std::atomic<bool>* stop = nullptr);

 private:
  struct State;
  std::unique_ptr<State> s_;
};

}  // namespace msk::recorder
