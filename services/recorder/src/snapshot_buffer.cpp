#include <recorder/snapshot_buffer.hpp>

#include <algorithm>

namespace msk::recorder {

SnapshotBuffer::SnapshotBuffer(std::chrono::nanoseconds window, uint64_t max_bytes)
    : window_(window), max_bytes_(max_bytes) {
  if (window.count() <= 0) throw RecorderError("the snapshot window must be positive");
}

void SnapshotBuffer::push(RecordedSample sample) {
  // Receive times from several readers may come slightly out of order: the window ends at
  // the newest one seen.
  newest_ns_ = samples_.empty() ? sample.receive_ns : std::max(newest_ns_, sample.receive_ns);
  bytes_ += sample.cdr.size();
  samples_.push_back(std::move(sample));
  evict(newest_ns_);
}

void SnapshotBuffer::evict(int64_t newest_ns) {
  while (!samples_.empty() &&
         (newest_ns - samples_.front().receive_ns > window_.count() || (bytes_ > max_bytes_ && samples_.size() > 1))) {
    bytes_ -= samples_.front().cdr.size();
    samples_.pop_front();
    ++evicted_;
  }
}

void SnapshotBuffer::write_to(BagWriter& bag) {
  while (!samples_.empty()) {
    bag.write(samples_.front());
    bytes_ -= samples_.front().cdr.size();
    samples_.pop_front();
  }
}

}  // namespace msk::recorder
