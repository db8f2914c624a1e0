#pragma once
/// \file A typed data writer.
#include <bus/errors.hpp>
#include <bus/participant.hpp>
#include <bus/qos.hpp>
#include <bus/sample_info.hpp>
#include <bus/type_support.hpp>

#include <atomic>
#include <chrono>
#include <memory>
#include <string>

namespace bus {

/// Writes samples of wire type T on one topic. Valid once constructed.
///
/// A reliable writer finds no room in its history when a keep-all history is full of samples a
/// reader has not acknowledged. A frame stream then never holds its pipeline up: a keep-last
/// (live) one drops the sample (dropped() counts it), a keep-all one (the lossless mode, a
/// fast source) waits, up to kLosslessPatience, so a slow reader slows the source.
template <class T>
class Writer {
 public:
  /// Creates the writer with the QoS of `profile`.
  /// \throws TypeMismatchError if the topic is known with another type; VendorError.
  Writer(const Participant& participant, const std::string& topic, QosProfile profile, int32_t stream_depth = 8)
      : Writer(participant, topic, qos_for(profile, stream_depth)) {}

  /// Creates the writer with explicit QoS settings.
  Writer(const Participant& participant, const std::string& topic, const QosSettings& qos)
      : Writer(participant, topic, participant.endpoint_qos(qos, true), Resolved{}) {}

  /// How long a lossless frame stream's write waits for room before it gives up.
  static constexpr std::chrono::seconds kLosslessPatience{60};

  /// Publishes a sample stamped now. \throws SampleError (a key longer than the wire
  /// allows), WriteTimeout (no room: not a live frame stream, or a lossless one after
  /// kLosslessPatience), VendorError.
  void write(const T& sample) { write(sample, now_ns()); }
  /// Publishes a sample with an explicit source timestamp (ns since the Unix epoch).
  void write(const T& sample, int64_t source_stamp_ns) {
    detail::check_keys(type_support<T>(), &sample, topic_);
    const auto give_up = std::chrono::steady_clock::now() + kLosslessPatience;
    for (;;) {
      try {
        impl_->write(&sample, source_stamp_ns);
        return;
      } catch (const WriteTimeout&) {
        if (on_full_ == OnFull::drop) {
          dropped_.fetch_add(1, std::memory_order_relaxed);
          return;
        }
        if (on_full_ == OnFull::fail || std::chrono::steady_clock::now() >= give_up) throw;
      }
    }
  }

  /// Live frame stream samples dropped because a reader held the history full.
  uint64_t dropped() const noexcept { return dropped_.load(std::memory_order_relaxed); }

  /// Number of matched readers now.
  size_t matched() const { return impl_->matched_count(); }
  /// Waits until at least `n` readers are matched; false on timeout.
  bool wait_for_matched(size_t n, std::chrono::milliseconds timeout) const {
    return detail::wait_for_matched(*impl_, n, timeout);
  }
  /// This writer's RTPS GUID: what a reader lists among its matched writers
  /// (Reader::matched_writers) once it has matched this writer.
  WriterGuid guid() const { return impl_->guid(); }
  /// Waits until every matched reliable reader acknowledged every sample written (before a
  /// short-lived writer goes away); false on timeout. \throws VendorError.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) { return impl_->wait_for_acknowledgments(timeout); }
  const std::string& topic() const noexcept { return topic_; }

 private:
  enum class OnFull { fail, drop, wait };
  struct Resolved {};
  Writer(const Participant& participant, const std::string& topic, const QosSettings& qos, Resolved)
      : participant_(detail::checked_backend(participant, topic, type_support<T>().type_name)),
        topic_(topic),
        // A keep-all stream is asked to lose nothing (lossless mode, a fast source): it waits.
        on_full_(!qos.frame_stream        ? OnFull::fail
                 : qos.history_depth == 0 ? OnFull::wait
                                          : OnFull::drop),
        impl_(participant_->create_writer(type_support<T>(), topic, qos, detail::EndpointMode::typed)) {}

  std::shared_ptr<detail::ParticipantBackend> participant_;  // outlives impl_
  std::string topic_;
  OnFull on_full_;
  std::atomic<uint64_t> dropped_{0};
  std::unique_ptr<detail::WriterBackend> impl_;
};

}  // namespace bus
