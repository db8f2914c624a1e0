#pragma once
/// \file The frames an input stream never delivered, counted from its frame indices: what a
/// live reader lost (dropped upstream, on a lossy link, or for this reader when it was too
/// slow), and what a restarted process missed while it was down.
#include <timing/clock.hpp>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>

namespace msk::runtime {

class FrameGaps {
 public:
  /// `resume_after`: the newest frame index the previous process of this service put out
  /// (LastFrameFile::previous()); the first frame of every stream then counts the frames
  /// after it as missed.
  explicit FrameGaps(std::optional<uint64_t> resume_after = std::nullopt) : resume_after_(resume_after) {}

  /// Records frame `frame` of stream `key` (a writer's instance: a subject, a subject and
  /// muscle) and returns how many frame indices were skipped before it: frames between the
  /// newest seen and this one. An older or repeated index (a looped replay, a failover resend)
  /// skips none. Thread-safe.
  uint64_t saw(const std::string& key, uint64_t frame);

  /// Frames missed over every stream so far.
  uint64_t missed() const;

 private:
  mutable std::mutex mutex_;
  std::optional<uint64_t> resume_after_;
  std::map<std::string, uint64_t> newest_;
  uint64_t missed_ = 0;
};

/// The newest frame index a service put out, kept in a small file so that the process a
/// supervisor restarts knows where the one before stopped, even after a SIGKILL (the file is
/// written in place every frame; the kernel keeps what a killed process wrote). The folder is
/// $MSK_STATE_DIR: msk-launch gives each run a fresh one, a systemd unit its runtime folder,
/// which lives across restarts only.
class LastFrameFile {
 public:
  /// No file: store() does nothing, previous() is none.
  LastFrameFile() = default;
  /// Opens (creating) `path` and reads the frame a previous process stored there.
  /// \throws std::runtime_error naming the file when it cannot be opened.
  explicit LastFrameFile(const std::filesystem::path& path);
  ~LastFrameFile();
  LastFrameFile(LastFrameFile&& other) noexcept;
  LastFrameFile& operator=(LastFrameFile&& other) noexcept;

  /// The frame the previous process stored, if any.
  std::optional<uint64_t> previous() const noexcept { return previous_; }
  /// How many readers the previous process's output had then, if it stored any.
  std::optional<size_t> previous_readers() const noexcept { return previous_readers_; }
  /// Stores `frame` and the matched `readers` of the output (one write in place). Errors are
  /// ignored: the figures are diagnostics.
  void store(uint64_t frame, size_t readers = 0) noexcept;

 private:
  int fd_ = -1;
  std::optional<uint64_t> previous_;
  std::optional<size_t> previous_readers_;
};

/// Holds a restarted stage's output until the readers its previous process had are matched
/// again, or until `limit` has passed: a volatile reader that has not yet discovered the new
/// writer would lose what it writes first, so downstream would lack more frames than the
/// stage counts as missed. Held input waits in the stage's DDS reader (a live reader's
/// keep-last history may drop the oldest, and the stage then counts those as missed too).
class ResumeGate {
 public:
  using Clock = timing::Clock;
  /// `readers`: LastFrameFile::previous_readers() (none or 0: open from the start). An empty
  /// `clock` is the steady clock.
  explicit ResumeGate(std::optional<size_t> readers, std::chrono::milliseconds limit = std::chrono::seconds(1),
                      Clock clock = {});
  /// True once `matched` readers reach the previous process's count or the limit has passed
  /// since construction; stays true from then on.
  bool open(size_t matched);
  /// Whether it has opened (asks nothing of the readers).
  bool is_open() const { return open_; }

 private:
  size_t readers_ = 0;
  Clock clock_;
  std::chrono::steady_clock::time_point deadline_;
  bool open_ = false;
};

}  // namespace msk::runtime
