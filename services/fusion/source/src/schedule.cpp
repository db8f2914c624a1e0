#include <fusion/source/schedule.hpp>

#include <cmath>
#include <stdexcept>
#include <string>

namespace msk::fusion::source {

FrameSchedule::FrameSchedule(int64_t frame_count, const ScheduleOptions& o)
    : start_(o.start_frame), end_(o.end_frame < 0 ? frame_count : o.end_frame), loop_(o.loop) {
  if (frame_count <= 0) throw std::invalid_argument("frame schedule: the trial has no frames");
  if (o.start_frame < 0)
    throw std::invalid_argument("frame schedule: start frame " + std::to_string(o.start_frame) + " is negative");
  if (end_ > frame_count)
    throw std::invalid_argument("frame schedule: end frame " + std::to_string(end_) + " is past the trial's " +
                                std::to_string(frame_count) + " frames");
  if (start_ >= end_)
    throw std::invalid_argument("frame schedule: start frame " + std::to_string(start_) +
                                " is not before the end frame " + std::to_string(end_) + " (exclusive)");
  if (o.max_frames < 0)
    throw std::invalid_argument("frame schedule: frame limit " + std::to_string(o.max_frames) + " is negative");
  limit_ = static_cast<uint64_t>(o.max_frames);
}

std::optional<uint64_t> FrameSchedule::total() const noexcept {
  const auto span = static_cast<uint64_t>(end_ - start_);
  if (!loop_) return limit_ > 0 && limit_ < span ? limit_ : span;
  if (limit_ > 0) return limit_;
  return std::nullopt;
}

std::optional<ScheduledFrame> FrameSchedule::next() {
  const auto span = static_cast<uint64_t>(end_ - start_);
  if (limit_ > 0 && sent_ >= limit_) return std::nullopt;
  if (!loop_ && sent_ >= span) return std::nullopt;
  const uint64_t loop = sent_ / span;
  const uint64_t within = sent_ % span;
  ScheduledFrame f{.row = start_ + static_cast<int64_t>(within),
                   .frame_index = static_cast<uint64_t>(start_) + loop * span + within,
                   .sequence = sent_,
                   .loop = loop};
  ++sent_;
  return f;
}

std::chrono::nanoseconds frame_offset(uint64_t sequence, double frame_rate_hz, double speed) {
  if (!(std::isfinite(frame_rate_hz) && frame_rate_hz > 0))
    throw std::invalid_argument("frame pacing: frame rate " + std::to_string(frame_rate_hz) + " Hz is not positive");
  if (!(std::isfinite(speed) && speed > 0))
    throw std::invalid_argument("frame pacing: speed " + std::to_string(speed) + " is not positive");
  const long double ns = static_cast<long double>(sequence) * 1e9L /
                         (static_cast<long double>(frame_rate_hz) * static_cast<long double>(speed));
  return std::chrono::nanoseconds(static_cast<int64_t>(std::llround(ns)));
}

}  // namespace msk::fusion::source
