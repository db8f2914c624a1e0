#pragma once
/// \file Writers and readers of serialized CDR samples, for the recorder: they move
/// payloads byte for byte without decoding them.
#include <bus/participant.hpp>
#include <bus/qos.hpp>
#include <bus/sample_info.hpp>

#include <chrono>
#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace bus {

/// One serialized sample as it travels: CDR bytes including the 4-byte encapsulation header.
struct SerializedSample {
  std::string topic;
  std::string type_name;
  std::vector<std::byte> cdr;
  SampleInfo info;
};

/// Writes CDR bytes on a topic of a wire-contract type named at run time.
class UntypedWriter {
 public:
  /// \throws TypeMismatchError if the type name is not in the wire contract or the topic
  /// is known with another type; VendorError.
  UntypedWriter(const Participant& participant, const std::string& topic, const std::string& type_name,
                const QosSettings& qos);
  /// Publishes the bytes unchanged. \throws SampleError when shorter than a CDR header.
  void write(std::span<const std::byte> cdr, int64_t source_stamp_ns);
  size_t matched() const { return impl_->matched_count(); }
  bool wait_for_matched(size_t n, std::chrono::milliseconds timeout) const;
  /// As Writer::wait_for_acknowledgments.
  bool wait_for_acknowledgments(std::chrono::milliseconds timeout) { return impl_->wait_for_acknowledgments(timeout); }

 private:
  std::shared_ptr<detail::ParticipantBackend> participant_;
  std::unique_ptr<detail::WriterBackend> impl_;
};

/// Reads CDR bytes from a topic of a wire-contract type named at run time.
class UntypedReader {
 public:
  /// \throws as UntypedWriter.
  UntypedReader(const Participant& participant, const std::string& topic, const std::string& type_name,
                const QosSettings& qos);
  std::optional<SerializedSample> try_take();
  /// Takes one sample's CDR into `cdr`, whose capacity is reused (a recorder's buffers go
  /// round instead of being allocated, faulted in and freed per sample); false when none waits.
  bool try_take_into(std::vector<std::byte>& cdr, SampleInfo& info) { return impl_->take_serialized(cdr, info); }
  std::optional<SerializedSample> take(std::chrono::milliseconds timeout);
  size_t matched() const { return impl_->matched_count(); }
  bool wait_for_matched(size_t n, std::chrono::milliseconds timeout) const;
  /// As Reader::matched_writers and Reader::matched_signal.
  std::vector<WriterGuid> matched_writers() const { return impl_->matched_writers(); }
  const std::shared_ptr<detail::Signal>& matched_signal() const noexcept { return impl_->matched_signal(); }
  const std::string& topic() const noexcept { return topic_; }
  const std::shared_ptr<detail::Signal>& signal() const noexcept { return impl_->signal(); }

 private:
  std::shared_ptr<detail::ParticipantBackend> participant_;
  std::string topic_;
  std::string type_name_;
  std::unique_ptr<detail::ReaderBackend> impl_;
};

}  // namespace bus
