#pragma once
/// \file Waiting on several readers at once.
#include <bus/detail/signal.hpp>

#include <chrono>
#include <memory>
#include <vector>

namespace bus {

/// Wakes when any attached reader may have data. Attach readers with `attach(reader)`
/// (anything with a `signal()`), then loop: `wait(timeout)`, `try_take()` each reader.
class WaitSet {
 public:
  WaitSet() = default;
  ~WaitSet();
  WaitSet(const WaitSet&) = delete;
  WaitSet& operator=(const WaitSet&) = delete;

  /// Attaches a reader; the reader must outlive the waitset or be detached first.
  template <class R>
  void attach(const R& reader) {
    attach_signal(reader.signal());
  }
  /// Attaches a reader's matched signal: the wait also wakes when the writers it has matched
  /// may have changed. The reader must outlive the waitset.
  template <class R>
  void attach_matched(const R& reader) {
    attach_signal(reader.matched_signal());
  }
  /// Waits until any attached reader was notified since the last wait; false on timeout.
  bool wait(std::chrono::milliseconds timeout);

 private:
  void attach_signal(const std::shared_ptr<detail::Signal>& signal);
  std::shared_ptr<detail::Signal> own_ = std::make_shared<detail::Signal>();
  std::vector<std::weak_ptr<detail::Signal>> attached_;
  uint64_t seen_ = 0;
};

}  // namespace bus
