#pragma once
/// \file A typed data writer.
#include <bus/participant.hpp>
#include <bus/qos.hpp>
#include <bus/sample_info.hpp>
#include <bus/type_support.hpp>

#include <chrono>
#include <memory>
#include <string>

namespace bus {

/// Writes samples of wire type T on one topic. Valid once constructed.
template <class T>
class Writer {
 public:
  /// Creates the writer with the QoS of `profile`.
  /// \throws TypeMismatchError if the topic is known with another type; VendorError.
  Writer(const Participant& participant, const std::string& topic, QosProfile profile, int32_t stream_depth = 8)
      : Writer(participant, topic, qos_for(profile, stream_depth)) {}

  /// Creates the writer with explicit QoS settings.
  Writer(const Participant& participant, const std::string& topic, const QosSettings& qos)
      : participant_(participant.backend()), topic_(topic) {
    detail::check_topic_type(participant, topic, type_support<T>().type_name);
    impl_ = participant_->create_writer(type_support<T>(), topic, qos, detail::EndpointMode::typed);
  }

  /// Publishes a sample stamped now. \throws SampleError (a key longer than the wire
  /// allows), VendorError.
  void write(const T& sample) { write(sample, now_ns()); }
  /// Publishes a sample with an explicit source timestamp (ns since the Unix epoch).
  void write(const T& sample, int64_t source_stamp_ns) {
    detail::check_keys(type_support<T>(), &sample, topic_);
    impl_->write(&sample, source_stamp_ns);
  }

  /// Number of matched readers now.
  size_t matched() const { return impl_->matched_count(); }
  /// Waits until at least `n` readers are matched; false on timeout.
  bool wait_for_matched(size_t n, std::chrono::milliseconds timeout) const {
    return detail::wait_for_count([this] { return impl_->matched_count(); }, n, timeout);
  }
  /// Waits until every matched reliable reader acknowledged every sample written (before a
  /// short-lived writer goes away); false on timeout. \throws VendorError.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) { return impl_->wait_for_acknowledgments(timeout); }
  const std::string& topic() const noexcept { return topic_; }

 private:
  std::shared_ptr<detail::ParticipantBackend> participant_;  // outlives impl_
  std::string topic_;
  std::unique_ptr<detail::WriterBackend> impl_;
};

}  // namespace bus
