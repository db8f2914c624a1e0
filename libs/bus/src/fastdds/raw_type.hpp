#pragma once
// A TopicDataType that carries serialized CDR bytes unchanged, under the name of a
// wire-contract type; keys are computed through the generated type.
#include "type_ops.hpp"

#include <cstddef>
#include <memory>
#include <mutex>
#include <vector>

namespace bus::fastdds {

/// The sample of RawPubSubType: CDR bytes with their 4-byte encapsulation header.
struct RawSample {
  std::vector<std::byte> cdr;
};

class RawPubSubType final : public eprosima::fastdds::dds::TopicDataType {
 public:
  explicit RawPubSubType(const detail::FastddsTypeOps& ops);

  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override { return new RawSample(); }
  void deleteData(void* data) override { delete static_cast<RawSample*>(data); }
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override;

  /// True when the bytes decode as the generated type (used to reject hostile input).
  bool valid(const RawSample& sample);

 private:
  /// Decodes the bytes into a new generated sample; nullptr when they are not valid CDR.
  void* decode(const RawSample& sample);

  const detail::FastddsTypeOps& ops_;
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> inner_;
  std::mutex inner_mutex_;  // the generated type's key buffers are not thread-safe
};

}  // namespace bus::fastdds
