#pragma once
/// \file A typed data reader: blocking take with timeout, non-blocking take, callback.
#include <bus/detail/dispatcher.hpp>
#include <bus/participant.hpp>
#include <bus/qos.hpp>
#include <bus/sample_info.hpp>
#include <bus/type_support.hpp>

#include <chrono>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace bus {

/// A sample and its metadata.
template <class T>
struct Received {
  T data;
  SampleInfo info;
};

/// Reads samples of wire type T from one topic. Valid once constructed.
template <class T>
class Reader {
 public:
  /// Creates the reader with the QoS of `profile`.
  /// \throws TypeMismatchError if the topic is known with another type; VendorError.
  Reader(const Participant& participant, const std::string& topic, QosProfile profile, int32_t stream_depth = 8)
      : Reader(participant, topic, qos_for(profile, stream_depth)) {}

  /// Creates the reader with explicit QoS settings.
  Reader(const Participant& participant, const std::string& topic, const QosSettings& qos)
      : participant_(detail::checked_backend(participant, topic, type_support<T>().type_name)),
        topic_(topic),
        impl_(participant_->create_reader(type_support<T>(), topic, participant.endpoint_qos(qos, false),
                                          detail::EndpointMode::typed)) {}

  ~Reader() {
    // Stop callbacks (thread or inline) before the endpoint goes.
    impl_->signal()->set_inline_hook({});
    dispatcher_.reset();
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// Takes the next sample if one is waiting; never blocks.
  std::optional<Received<T>> try_take() {
    Received<T> r;
    if (!impl_->take(&r.data, r.info)) return std::nullopt;
    return r;
  }

  /// Takes the next sample, waiting up to `timeout`; nullopt on timeout.
  std::optional<Received<T>> take(std::chrono::milliseconds timeout) {
    return detail::take_with_timeout(*impl_->signal(), timeout, [this] { return try_take(); });
  }

  /// Calls `callback` on a dispatch thread of this reader for every sample, in order,
  /// until the reader is destroyed. Replaces a callback set before.
  void on_data(std::function<void(Received<T>&&)> callback) {
    impl_->signal()->set_inline_hook({});
    dispatcher_.reset();
    dispatcher_ = std::make_unique<detail::Dispatcher>(impl_->signal(), [this, cb = std::move(callback)] {
      while (auto r = try_take()) cb(std::move(*r));
    });
  }

  /// Calls `callback` for every sample directly on the thread that delivers it: the
  /// vendor's receive (listener) thread, or the writer's own thread when the writer is in
  /// this process on the same vendor. The lowest-latency path, for callbacks that return
  /// quickly. Replaces a callback set before; an empty function removes it.
  void on_data_inline(std::function<void(Received<T>&&)> callback) {
    dispatcher_.reset();
    if (!callback) return impl_->signal()->set_inline_hook({});
    impl_->signal()->set_inline_hook([this, cb = std::move(callback)] {
      while (auto r = try_take()) cb(std::move(*r));
    });
  }

  size_t matched() const { return impl_->matched_count(); }
  /// Waits until at least `n` writers are matched; false on timeout.
  bool wait_for_matched(size_t n, std::chrono::milliseconds timeout) const {
    return detail::wait_for_matched(*impl_, n, timeout);
  }
  /// The GUIDs of the writers this reader has matched now. A volatile reader drops what a
  /// writer sent before this reader matched it, whatever the writer's own matched count says.
  std::vector<WriterGuid> matched_writers() const { return impl_->matched_writers(); }
  /// The signal raised when the matched writers may have changed (for WaitSet::attach_matched).
  const std::shared_ptr<detail::Signal>& matched_signal() const noexcept { return impl_->matched_signal(); }
  const std::string& topic() const noexcept { return topic_; }
  /// The signal raised when data arrives (for WaitSet).
  const std::shared_ptr<detail::Signal>& signal() const noexcept { return impl_->signal(); }

 private:
  std::shared_ptr<detail::ParticipantBackend> participant_;
  std::string topic_;
  std::unique_ptr<detail::ReaderBackend> impl_;
  std::unique_ptr<detail::Dispatcher> dispatcher_;
};

}  // namespace bus
