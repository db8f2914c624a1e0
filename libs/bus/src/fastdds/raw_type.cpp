#include "raw_type.hpp"

#include <cstring>

namespace bus::fastdds {

using eprosima::fastrtps::rtps::SerializedPayload_t;

RawPubSubType::RawPubSubType(const detail::FastddsTypeOps& ops) : ops_(ops), inner_(ops.make_type()) {
  setName(inner_->getName());
  m_typeSize = inner_->m_typeSize;
  m_isGetKeyDefined = inner_->m_isGetKeyDefined;
}

bool RawPubSubType::serialize(void* data, SerializedPayload_t* payload) {
  const auto& s = *static_cast<const RawSample*>(data);
  if (s.cdr.size() < 4) return false;
  const auto size = static_cast<uint32_t>(s.cdr.size());
  if (payload->max_size < size) payload->reserve(size);
  std::memcpy(payload->data, s.cdr.data(), size);
  payload->length = size;
  payload->encapsulation = static_cast<uint8_t>(s.cdr[1]) == 1 ? CDR_LE : CDR_BE;
  return true;
}

bool RawPubSubType::deserialize(SerializedPayload_t* payload, void* data) {
  auto& s = *static_cast<RawSample*>(data);
  const auto* first = reinterpret_cast<const std::byte*>(payload->data);
  s.cdr.assign(first, first + payload->length);
  return true;
}

std::function<uint32_t()> RawPubSubType::getSerializedSizeProvider(void* data) {
  const auto size = static_cast<uint32_t>(static_cast<const RawSample*>(data)->cdr.size());
  return [size] { return size; };
}

void* RawPubSubType::decode(const RawSample& sample) {
  SerializedPayload_t copy(static_cast<uint32_t>(sample.cdr.size()));
  std::memcpy(copy.data, sample.cdr.data(), sample.cdr.size());
  copy.length = static_cast<uint32_t>(sample.cdr.size());
  void* obj = ops_.create_sample();
  if (!inner_->deserialize(&copy, obj)) {
    ops_.destroy_sample(obj);
    return nullptr;
  }
  return obj;
}

bool RawPubSubType::valid(const RawSample& sample) {
  if (sample.cdr.size() < 4) return false;
  std::lock_guard lock(inner_mutex_);
  void* obj = decode(sample);
  if (obj == nullptr) return false;
  ops_.destroy_sample(obj);
  return true;
}

bool RawPubSubType::getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) {
  if (!m_isGetKeyDefined) return false;
  std::lock_guard lock(inner_mutex_);
  void* obj = decode(*static_cast<const RawSample*>(data));
  if (obj == nullptr) return false;
  bool ok = false;
  try {
    // The generated key serializer throws when a key exceeds its fixed buffer (hostile bytes).
    ok = inner_->getKey(obj, handle, force_md5);
  } catch (const std::exception&) {
    ok = false;
  }
  ops_.destroy_sample(obj);
  return ok;
}

}  // namespace bus::fastdds
