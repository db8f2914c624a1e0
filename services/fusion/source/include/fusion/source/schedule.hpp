#pragma once
/// \file Which trial rows the motion source sends, in which order, with which frame index,
/// and when: pure logic, no bus.
#include <chrono>
#include <cstdint>
#include <optional>

namespace msk::fusion::source {

/// The rows of a trial to stream and how often.
struct ScheduleOptions {
  int64_t start_frame = 0;  ///< first row sent (0-based trial row index, inclusive)
  int64_t end_frame = -1;   ///< row after the last one sent (exclusive); < 0: the trial's end
  bool loop = false;        ///< start over at start_frame after the last row
  int64_t max_frames = 0;   ///< stop after this many frames in all; 0: no limit
};

/// One frame to send.
struct ScheduledFrame {
  int64_t row = 0;           ///< trial row index
  uint64_t frame_index = 0;  ///< row + loop * (end_frame - start_frame): keeps increasing across loops
  uint64_t sequence = 0;     ///< 0, 1, 2, ...: the how-many-th frame this is
  uint64_t loop = 0;         ///< pass over the range (0 for the first)
};

/// The sequence of frames a stream sends: rows start_frame .. end_frame-1, again and again
/// when looping, cut after max_frames.
class FrameSchedule {
 public:
  /// \param frame_count rows of the trial.
  /// \throws std::invalid_argument when frame_count <= 0, start_frame is negative or not
  ///   below the end, end_frame exceeds frame_count, or max_frames is negative.
  FrameSchedule(int64_t frame_count, const ScheduleOptions& options);

  /// The next frame, or nullopt when the schedule is done (never, for a loop without a limit).
  std::optional<ScheduledFrame> next();

  int64_t first_row() const noexcept { return start_; }
  /// Row after the last one sent (exclusive).
  int64_t end_row() const noexcept { return end_; }
  /// Frames in all; nullopt for an endless loop.
  std::optional<uint64_t> total() const noexcept;

 private:
  int64_t start_;
  int64_t end_;
  bool loop_;
  uint64_t limit_;  // 0: none
  uint64_t sent_ = 0;
};

/// When the frame number `sequence` of a stream is due, relative to the first one: sequence /
/// (frame_rate_hz * speed) seconds, computed from the sequence number each time (absolute
/// deadlines, so rounding never accumulates).
/// \param frame_rate_hz the trial's rate (> 0, finite). \param speed 1 real time, 2 twice as fast (> 0, finite).
/// \throws std::invalid_argument on a rate or speed that is not positive and finite.
std::chrono::nanoseconds frame_offset(uint64_t sequence, double frame_rate_hz, double speed);

}  // namespace msk::fusion::source
