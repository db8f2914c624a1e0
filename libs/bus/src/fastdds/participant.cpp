#include "backend.hpp"

#include "../backends.hpp"
#include "raw_type.hpp"

#include <bus/errors.hpp>

#include <fastdds/rtps/builtin/data/ReaderProxyData.h>
#include <fastdds/rtps/builtin/data/WriterProxyData.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <sstream>

namespace bus::fastdds {
namespace {

using eprosima::fastrtps::Duration_t;

std::string guid_text(const eprosima::fastrtps::rtps::GUID_t& g) {
  std::ostringstream s;
  s << g;
  return s.str();
}

/// The builtin security plugins and the identity's files, as participant properties.
void set_security(dds::DomainParticipantQos& qos, const msk::security::SecurityFiles& f) {
  auto& props = qos.properties().properties();
  auto prop = [&props](const std::string& name, const std::string& value) { props.emplace_back(name, value); };
  // Fast DDS takes only file:// URIs with an absolute path.
  auto uri = [](const std::filesystem::path& p) { return "file://" + p.string(); };
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.";
  const std::string access = "dds.sec.access.builtin.Access-Permissions.";
  prop("dds.sec.auth.plugin", "builtin.PKI-DH");
  prop(auth + "identity_ca", uri(f.identity_ca));
  prop(auth + "identity_certificate", uri(f.identity_certificate));
  prop(auth + "private_key", uri(f.private_key));
  prop("dds.sec.access.plugin", "builtin.Access-Permissions");
  prop(access + "permissions_ca", uri(f.permissions_ca));
  prop(access + "governance", uri(f.governance));
  prop(access + "permissions", uri(f.permissions));
  prop("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
}

dds::DomainParticipantQos participant_qos(const ParticipantOptions& options) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  dds::DomainParticipantQos qos = factory->get_default_participant_qos();
  if (!options.config_file.empty()) {
    if (factory->load_XML_profiles_file(options.config_file) != ReturnCode_t::RETCODE_OK)
      throw ConfigError("Fast DDS could not load XML profiles file '" + options.config_file + "'");
    if (factory->get_participant_qos_from_profile("msk_participant", qos) != ReturnCode_t::RETCODE_OK)
      throw ConfigError("Fast DDS XML profiles file '" + options.config_file +
                        "' has no participant profile named 'msk_participant'");
  } else {
    // Large samples from Cyclone overflow the default ~208 KB socket buffers.
    qos.transport().send_socket_buffer_size = 4 << 20;
    qos.transport().listen_socket_buffer_size = 4 << 20;
  }
  qos.name(options.name);
  if (options.security.enabled()) set_security(qos, options.security);
  auto& disc = qos.wire_protocol().builtin.discovery_config;
  const double lease_s = static_cast<double>(participant_lease(options).count()) / 1000.0;
  disc.leaseDuration = Duration_t(lease_s);
  disc.leaseDuration_announcementperiod = Duration_t(lease_s / 4);
  return qos;
}

}  // namespace

WriterGuid to_writer_guid(const eprosima::fastrtps::rtps::GUID_t& guid) {
  WriterGuid out;
  std::memcpy(out.bytes.data(), guid.guidPrefix.value, 12);
  std::memcpy(out.bytes.data() + 12, guid.entityId.value, 4);
  return out;
}

void DiscoveryListener::on_publisher_discovery(dds::DomainParticipant*,
                                               eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) {
  record_writer(std::move(info));
  changed_->notify();
}

void DiscoveryListener::record_writer(eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) {
  using S = eprosima::fastrtps::rtps::WriterDiscoveryInfo::DISCOVERY_STATUS;
  std::lock_guard lock(mutex_);
  const std::string key = guid_text(info.info.guid());
  if (info.status == S::REMOVED_WRITER) {
    endpoints_.erase(key);
    writers_.erase(key);
    return;
  }
  endpoints_[key] = {info.info.topicName().to_string(), info.info.typeName().to_string()};
  const auto& guid = info.info.guid();
  if (guid.guidPrefix == own_prefix_) return;
  DiscoveredWriter w{.topic = info.info.topicName().to_string(), .type_name = info.info.typeName().to_string()};
  w.guid = to_writer_guid(guid);
  const auto& qos = info.info.m_qos;
  w.reliability =
      qos.m_reliability.kind == dds::RELIABLE_RELIABILITY_QOS ? Reliability::reliable : Reliability::best_effort;
  w.durability =
      qos.m_durability.kind == dds::VOLATILE_DURABILITY_QOS ? Durability::volatile_ : Durability::transient_local;
  w.ownership = qos.m_ownership.kind == dds::EXCLUSIVE_OWNERSHIP_QOS ? Ownership::exclusive : Ownership::shared;
  w.ownership_strength = static_cast<int32_t>(qos.m_ownershipStrength.value);
  writers_[key] = w;  // history_depth stays -1: SEDP does not carry it
}

void DiscoveryListener::set_own_prefix(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) {
  std::lock_guard lock(mutex_);
  own_prefix_ = prefix;
}

std::vector<DiscoveredWriter> DiscoveryListener::writers() const {
  std::lock_guard lock(mutex_);
  std::vector<DiscoveredWriter> out;
  out.reserve(writers_.size());
  for (const auto& [guid, w] : writers_) out.push_back(w);
  return out;
}

void DiscoveryListener::on_subscriber_discovery(dds::DomainParticipant*,
                                                eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) {
  using S = eprosima::fastrtps::rtps::ReaderDiscoveryInfo::DISCOVERY_STATUS;
  {
    std::lock_guard lock(mutex_);
    const std::string key = guid_text(info.info.guid());
    if (info.status == S::REMOVED_READER)
      endpoints_.erase(key);
    else
      endpoints_[key] = {info.info.topicName().to_string(), info.info.typeName().to_string()};
  }
  changed_->notify();
}

void DiscoveryListener::add_local(const std::string& topic, const std::string& type) {
  {
    std::lock_guard lock(mutex_);
    local_.push_back({topic, type});
  }
  changed_->notify();
}

std::vector<DiscoveredTopic> DiscoveryListener::topics() const {
  std::lock_guard lock(mutex_);
  std::vector<DiscoveredTopic> out = local_;
  for (const auto& [guid, t] : endpoints_)
    if (std::find(out.begin(), out.end(), t) == out.end()) out.push_back(t);
  return out;
}

FastddsParticipant::FastddsParticipant(const ParticipantOptions& options) {
  auto* factory = dds::DomainParticipantFactory::get_instance();
  participant_.reset(check_created(
      factory->create_participant(options.domain, participant_qos(options), &listener_, dds::StatusMask::none()),
      "create participant on domain " + std::to_string(options.domain)));
  listener_.set_own_prefix(participant_->guid().guidPrefix);
  dds::PublisherQos pub = dds::PUBLISHER_QOS_DEFAULT;
  dds::SubscriberQos sub = dds::SUBSCRIBER_QOS_DEFAULT;
  if (!options.partition.empty()) {
    pub.partition().push_back(options.partition.c_str());
    sub.partition().push_back(options.partition.c_str());
  }
  // A reader's listener may be called as soon as the reader is enabled, before
  // create_datareader has returned it: each reader enables itself once it is whole.
  sub.entity_factory().autoenable_created_entities = false;
  publisher_ = own(participant_.get(), participant_->create_publisher(pub), "create publisher");
  subscriber_ = own(participant_.get(), participant_->create_subscriber(sub), "create subscriber");
}

std::array<uint8_t, 12> FastddsParticipant::guid_prefix() const {
  std::array<uint8_t, 12> p{};
  const auto& prefix = participant_->guid().guidPrefix;
  std::copy(prefix.value, prefix.value + 12, p.begin());
  return p;
}

FastddsParticipant::~FastddsParticipant() = default;

dds::Topic* FastddsParticipant::topic_for(const TypeSupport& type, const std::string& name, detail::EndpointMode mode) {
  if (type.fastdds == nullptr) throw ConfigError(std::string("type ") + type.type_name + " has no Fast DDS support");
  std::lock_guard lock(mutex_);
  auto reg = registered_.find(type.type_name);
  if (reg == registered_.end()) {
    dds::TypeSupport ts(mode == detail::EndpointMode::typed
                            ? type.fastdds->make_type()
                            : static_cast<dds::TopicDataType*>(new RawPubSubType(*type.fastdds)));
    check(ts.register_type(participant_.get()), std::string("register type ") + type.type_name);
    registered_.emplace(type.type_name, mode);
  } else if (reg->second != mode) {
    throw ConfigError(std::string("type ") + type.type_name +
                      " is already used by this Fast DDS participant in the other (typed/serialized) mode; use a "
                      "separate participant");
  }
  if (auto existing = topics_.find(name); existing != topics_.end()) {
    const std::string& type_name = existing->second->get_type_name();
    if (type_name != type.type_name)
      throw TypeMismatchError("topic '" + name + "' already has type '" + type_name + "', not '" + type.type_name +
                              "'");
    return existing->second.get();
  }
  auto topic = own(participant_.get(), participant_->create_topic(name, type.type_name, dds::TOPIC_QOS_DEFAULT),
                   "create topic", name);
  listener_.add_local(name, type.type_name);
  return topics_.emplace(name, std::move(topic)).first->second.get();
}

std::unique_ptr<detail::WriterBackend> FastddsParticipant::create_writer(const TypeSupport& type,
                                                                         const std::string& topic,
                                                                         const QosSettings& qos,
                                                                         detail::EndpointMode mode) {
  return make_writer(publisher_.get(), topic_for(type, topic, mode), type, qos, mode);
}

std::unique_ptr<detail::ReaderBackend> FastddsParticipant::create_reader(const TypeSupport& type,
                                                                         const std::string& topic,
                                                                         const QosSettings& qos,
                                                                         detail::EndpointMode mode) {
  return make_reader(subscriber_.get(), topic_for(type, topic, mode), type, qos, mode);
}

}  // namespace bus::fastdds

namespace bus::detail {
std::shared_ptr<ParticipantBackend> make_fastdds_participant(const ParticipantOptions& options) {
  return std::make_shared<fastdds::FastddsParticipant>(options);
}
}  // namespace bus::detail
