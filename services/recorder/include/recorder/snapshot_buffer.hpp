#pragma once
/// \file The snapshot mode's memory: the last N seconds of samples, written on request.
#include <recorder/bag_writer.hpp>

#include <chrono>
#include <cstdint>
#include <deque>

namespace msk::recorder {

/// Keeps the samples whose receive time lies within `window` of the newest one (and at
/// most `max_bytes` of payload; the oldest go first).
class SnapshotBuffer {
 public:
  /// \throws RecorderError for a window that is not positive.
  explicit SnapshotBuffer(std::chrono::nanoseconds window, uint64_t max_bytes = 2ull << 30);

  void push(RecordedSample sample);
  /// Writes every buffered sample, oldest first, and empties the buffer.
  void write_to(BagWriter& bag);

  size_t size() const noexcept { return samples_.size(); }
  uint64_t bytes() const noexcept { return bytes_; }
  /// Samples pushed out of the window (by age or by the byte cap).
  uint64_t evicted() const noexcept { return evicted_; }

 private:
  void evict(int64_t newest_ns);

  std::chrono::nanoseconds window_;
  uint64_t max_bytes_;
  std::deque<RecordedSample> samples_;
  uint64_t bytes_ = 0;
  uint64_t evicted_ = 0;
  int64_t newest_ns_ = 0;
};

}  // namespace msk::recorder
