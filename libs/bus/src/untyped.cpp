#include <bus/errors.hpp>
#include <bus/untyped.hpp>

namespace bus {
namespace {

const TypeSupport& support_for(const std::string& type_name) {
  const TypeSupport* t = find_type_support(type_name);
  if (t == nullptr) throw TypeMismatchError("type '" + type_name + "' is not part of the wire contract (idl/)");
  return *t;
}

}  // namespace

const TypeSupport* find_type_support(std::string_view type_name) noexcept {
  for (const TypeSupport* t : all_type_supports())
    if (type_name == t->type_name) return t;
  return nullptr;
}

UntypedWriter::UntypedWriter(const Participant& participant, const std::string& topic, const std::string& type_name,
                             const QosSettings& qos)
    : participant_(participant.backend()) {
  const TypeSupport& type = support_for(type_name);
  detail::check_topic_type(participant, topic, type_name);
  impl_ =
      participant_->create_writer(type, topic, participant.endpoint_qos(qos, true), detail::EndpointMode::serialized);
}

void UntypedWriter::write(std::span<const std::byte> cdr, int64_t source_stamp_ns) {
  if (cdr.size() < 4)
    throw SampleError("serialized sample of " + std::to_string(cdr.size()) + " bytes has no CDR header");
  impl_->write_serialized(cdr, source_stamp_ns);
}

bool UntypedWriter::wait_for_matched(size_t n, std::chrono::milliseconds timeout) const {
  return detail::wait_for_matched(*impl_, n, timeout);
}

UntypedReader::UntypedReader(const Participant& participant, const std::string& topic, const std::string& type_name,
                             const QosSettings& qos)
    : participant_(participant.backend()), topic_(topic), type_name_(type_name) {
  const TypeSupport& type = support_for(type_name);
  detail::check_topic_type(participant, topic, type_name);
  impl_ =
      participant_->create_reader(type, topic, participant.endpoint_qos(qos, false), detail::EndpointMode::serialized);
}

std::optional<SerializedSample> UntypedReader::try_take() {
  SerializedSample s{.topic = topic_, .type_name = type_name_, .cdr = {}, .info = {}};
  if (!impl_->take_serialized(s.cdr, s.info)) return std::nullopt;
  return s;
}

std::optional<SerializedSample> UntypedReader::take(std::chrono::milliseconds timeout) {
  return detail::take_with_timeout(*impl_->signal(), timeout, [this] { return try_take(); });
}

bool UntypedReader::wait_for_matched(size_t n, std::chrono::milliseconds timeout) const {
  return detail::wait_for_matched(*impl_, n, timeout);
}

}  // namespace bus
