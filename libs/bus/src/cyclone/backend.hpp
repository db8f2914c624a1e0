#pragma once
// Cyclone DDS implementation of the backend interface.
#include "check.hpp"
#include "type_ops.hpp"

#include <bus/detail/backend.hpp>
#include <bus/participant.hpp>

#include <map>
#include <memory>
#include <mutex>
#include <string>

namespace bus::cyclone {

/// A Cyclone domain created with the product's tuning (and the user's config file),
/// shared by all participants of one domain id in this process.
class Domain;

class CycloneParticipant final : public detail::ParticipantBackend {
 public:
  explicit CycloneParticipant(const ParticipantOptions& options);
  ~CycloneParticipant() override;

  std::unique_ptr<detail::WriterBackend> create_writer(const TypeSupport& type, const std::string& topic,
                                                       const QosSettings& qos, detail::EndpointMode mode) override;
  std::unique_ptr<detail::ReaderBackend> create_reader(const TypeSupport& type, const std::string& topic,
                                                       const QosSettings& qos, detail::EndpointMode mode) override;
  std::vector<DiscoveredTopic> discovered_topics() override;
  std::vector<DiscoveredWriter> discovered_writers() override;
  Vendor vendor() const noexcept override { return Vendor::cyclone; }
  std::array<uint8_t, 12> guid_prefix() const override {
    std::array<uint8_t, 12> p{};
    std::copy(own_guid_.v, own_guid_.v + 12, p.begin());
    return p;
  }

 private:
  /// Takes the pending discovery samples of `reader`; `writers` is true for DCPSPublication.
  void drain_builtin(dds_entity_t reader, bool writers);

  std::shared_ptr<Domain> domain_;
  Entity participant_;
  Entity publisher_;
  Entity subscriber_;
  dds_guid_t own_guid_{};
  Entity builtin_publications_;
  Entity builtin_subscriptions_;
  std::mutex discovery_mutex_;
  std::map<std::string, DiscoveredTopic> endpoints_;  // by endpoint GUID text
  std::map<std::string, DiscoveredWriter> writers_;   // remote writers, by GUID text
};

/// The endpoint QoS for a role, with XCDR1 pinned and durability explicit.
void apply_endpoint_qos(dds_qos_t* qos, const QosSettings& settings);

/// Creates a writer/reader on `topic_name`; the endpoint owns its topic handle.
std::unique_ptr<detail::WriterBackend> make_writer(dds_entity_t participant, dds_entity_t publisher,
                                                   const TypeSupport& type, const std::string& topic_name,
                                                   const QosSettings& qos, detail::EndpointMode mode);
std::unique_ptr<detail::ReaderBackend> make_reader(dds_entity_t participant, dds_entity_t subscriber,
                                                   const TypeSupport& type, const std::string& topic_name,
                                                   const QosSettings& qos, detail::EndpointMode mode);

}  // namespace bus::cyclone
