#pragma once
// Fast DDS implementation of the backend interface.
#include "check.hpp"
#include "handles.hpp"
#include "type_ops.hpp"

#include <bus/detail/backend.hpp>
#include <bus/participant.hpp>

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>
#include <fastdds/dds/topic/Topic.hpp>

#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace bus::fastdds {

namespace dds = eprosima::fastdds::dds;

/// The bus's form of a Fast DDS GUID (prefix, then entity id).
WriterGuid to_writer_guid(const eprosima::fastrtps::rtps::GUID_t& guid);

/// Records the topics of every writer and reader discovered on the domain.
class DiscoveryListener final : public dds::DomainParticipantListener {
 public:
  /// `changed` is raised after every discovery callback.
  explicit DiscoveryListener(std::shared_ptr<detail::Signal> changed) : changed_(std::move(changed)) {}
  void on_publisher_discovery(dds::DomainParticipant*, eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override;
  void on_subscriber_discovery(dds::DomainParticipant*, eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override;
  std::vector<DiscoveredTopic> topics() const;
  std::vector<DiscoveredWriter> writers() const;
  /// The participant whose own writers writers() leaves out.
  void set_own_prefix(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix);
  void add_local(const std::string& topic, const std::string& type);

 private:
  void record_writer(eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info);
  std::shared_ptr<detail::Signal> changed_;
  mutable std::mutex mutex_;
  std::map<std::string, DiscoveredTopic> endpoints_;  // by endpoint GUID text
  std::vector<DiscoveredTopic> local_;
  std::map<std::string, DiscoveredWriter> writers_;  // remote writers, by GUID text
  eprosima::fastrtps::rtps::GuidPrefix_t own_prefix_;
};

class FastddsParticipant final : public detail::ParticipantBackend {
 public:
  explicit FastddsParticipant(const ParticipantOptions& options);
  ~FastddsParticipant() override;

  std::unique_ptr<detail::WriterBackend> create_writer(const TypeSupport& type, const std::string& topic,
                                                       const QosSettings& qos, detail::EndpointMode mode) override;
  std::unique_ptr<detail::ReaderBackend> create_reader(const TypeSupport& type, const std::string& topic,
                                                       const QosSettings& qos, detail::EndpointMode mode) override;
  std::vector<DiscoveredTopic> discovered_topics() override { return listener_.topics(); }
  std::vector<DiscoveredWriter> discovered_writers() override { return listener_.writers(); }
  Vendor vendor() const noexcept override { return Vendor::fastdds; }
  std::array<uint8_t, 12> guid_prefix() const override;

 private:
  /// Registers the type (generated or raw) once and returns the topic, created once.
  dds::Topic* topic_for(const TypeSupport& type, const std::string& name, detail::EndpointMode mode);

  DiscoveryListener listener_{discovery_};  // before participant_: outlives it
  ParticipantHandle participant_;
  Child<dds::DomainParticipant, dds::Publisher> publisher_;
  Child<dds::DomainParticipant, dds::Subscriber> subscriber_;  // creates its readers disabled
  std::mutex mutex_;
  std::map<std::string, detail::EndpointMode> registered_;  // type name -> how it was registered
  std::map<std::string, Child<dds::DomainParticipant, dds::Topic>> topics_;  // by name, under mutex_
};

/// The bus QoS `s` on the publisher's default writer QoS, with the interop settings.
dds::DataWriterQos writer_qos(dds::Publisher* publisher, const QosSettings& s);
/// The bus QoS `s` on the subscriber's default reader QoS, with the interop settings.
dds::DataReaderQos reader_qos(dds::Subscriber* subscriber, const QosSettings& s);

std::unique_ptr<detail::WriterBackend> make_writer(dds::Publisher* publisher, dds::Topic* topic,
                                                   const TypeSupport& type, const QosSettings& qos,
                                                   detail::EndpointMode mode);
std::unique_ptr<detail::ReaderBackend> make_reader(dds::Subscriber* subscriber, dds::Topic* topic,
                                                   const TypeSupport& type, const QosSettings& qos,
                                                   detail::EndpointMode mode);

}  // namespace bus::fastdds
