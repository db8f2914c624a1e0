#include "backend.hpp"

#include "../backends.hpp"

#include <bus/errors.hpp>

#include <algorithm>
#include <cstring>
#include <filesystem>

namespace bus::cyclone {
namespace {

std::string guid_text(const dds_guid_t& g) {
  WriterGuid w;
  std::memcpy(w.bytes.data(), g.v, 16);
  return w.to_string();
}

/// The builtin security plugins (Debian's build finds them by these short names) and the
/// identity's files, as participant QoS properties: each participant of a process may have
/// its own identity, where a domain config would give one to all.
void set_security(dds_qos_t* qos, const msk::security::SecurityFiles& f) {
  auto prop = [qos](const char* name, const std::string& value) { dds_qset_prop(qos, name, value.c_str()); };
  auto uri = [](const std::filesystem::path& p) { return "file:" + p.string(); };
  prop("dds.sec.auth.library.path", "dds_security_auth");
  prop("dds.sec.auth.library.init", "init_authentication");
  prop("dds.sec.auth.library.finalize", "finalize_authentication");
  prop("dds.sec.access.library.path", "dds_security_ac");
  prop("dds.sec.access.library.init", "init_access_control");
  prop("dds.sec.access.library.finalize", "finalize_access_control");
  prop("dds.sec.crypto.library.path", "dds_security_crypto");
  prop("dds.sec.crypto.library.init", "init_crypto");
  prop("dds.sec.crypto.library.finalize", "finalize_crypto");
  prop("dds.sec.auth.identity_ca", uri(f.identity_ca));
  prop("dds.sec.auth.identity_certificate", uri(f.identity_certificate));
  prop("dds.sec.auth.private_key", uri(f.private_key));
  prop("dds.sec.access.permissions_ca", uri(f.permissions_ca));
  prop("dds.sec.access.governance", uri(f.governance));
  prop("dds.sec.access.permissions", uri(f.permissions));
}

}  // namespace

class Domain {
 public:
  Domain(uint32_t id, const std::string& config) : config_(config) {
    std::string uri(cyclone_interop_tuning_xml());
    if (!config.empty()) uri += ",file://" + config;
    const dds_entity_t h = dds_create_domain(id, uri.c_str());
    if (h < 0)
      throw ConfigError("Cyclone DDS could not create domain " + std::to_string(id) +
                        (config.empty() ? std::string() : " with config file '" + config + "'") + ": " +
                        dds_strretcode(h));
    handle_ = Entity(h, "create domain");
  }
  const std::string& config() const noexcept { return config_; }

  /// The process-wide domain for `id`, created on first use.
  static std::shared_ptr<Domain> acquire(uint32_t id, const std::string& config) {
    static std::mutex mutex;
    static std::map<uint32_t, std::weak_ptr<Domain>> domains;
    std::lock_guard lock(mutex);
    if (auto d = domains[id].lock()) {
      if (d->config() != config)
        throw ConfigError("Cyclone DDS domain " + std::to_string(id) + " already runs with config '" + d->config() +
                          "' in this process; cannot also use '" + config + "'");
      return d;
    }
    auto d = std::make_shared<Domain>(id, config);
    domains[id] = d;
    return d;
  }

 private:
  std::string config_;
  Entity handle_;
};

CycloneParticipant::CycloneParticipant(const ParticipantOptions& options)
    : domain_(Domain::acquire(options.domain, options.config_file)) {
  Qos pqos;
  dds_qset_liveliness(pqos.get(), DDS_LIVELINESS_AUTOMATIC, DDS_MSECS(participant_lease(options).count()));
  if (options.security.enabled()) set_security(pqos.get(), options.security);
  participant_ = Entity(dds_create_participant(options.domain, pqos.get(), nullptr), "create participant");
  Qos group;
  if (!options.partition.empty()) dds_qset_partition1(group.get(), options.partition.c_str());
  publisher_ = Entity(dds_create_publisher(participant_.get(), group.get(), nullptr), "create publisher");
  subscriber_ = Entity(dds_create_subscriber(participant_.get(), group.get(), nullptr), "create subscriber");
  check(dds_get_guid(participant_.get(), &own_guid_), "participant GUID");
  // Discovery data raises the discovery signal; the samples are taken when asked for.
  Listener listener(discovery_.get());
  dds_lset_data_available(listener.get(), [](dds_entity_t, void* arg) { static_cast<detail::Signal*>(arg)->notify(); });
  builtin_publications_ =
      Entity(dds_create_reader(participant_.get(), DDS_BUILTIN_TOPIC_DCPSPUBLICATION, nullptr, listener.get()),
             "create DCPSPublication reader");
  builtin_subscriptions_ =
      Entity(dds_create_reader(participant_.get(), DDS_BUILTIN_TOPIC_DCPSSUBSCRIPTION, nullptr, listener.get()),
             "create DCPSSubscription reader");
}

CycloneParticipant::~CycloneParticipant() = default;

std::unique_ptr<detail::WriterBackend> CycloneParticipant::create_writer(const TypeSupport& type,
                                                                         const std::string& topic,
                                                                         const QosSettings& qos,
                                                                         detail::EndpointMode mode) {
  return make_writer(participant_.get(), publisher_.get(), type, topic, qos, mode);
}

std::unique_ptr<detail::ReaderBackend> CycloneParticipant::create_reader(const TypeSupport& type,
                                                                         const std::string& topic,
                                                                         const QosSettings& qos,
                                                                         detail::EndpointMode mode) {
  return make_reader(participant_.get(), subscriber_.get(), type, topic, qos, mode);
}

namespace {

/// The announced QoS of a discovered writer.
DiscoveredWriter discovered_writer(const dds_builtintopic_endpoint_t& ep) {
  DiscoveredWriter w{.topic = ep.topic_name ? ep.topic_name : "", .type_name = ep.type_name ? ep.type_name : ""};
  std::memcpy(w.guid.bytes.data(), ep.key.v, 16);
  dds_reliability_kind_t rel{};
  dds_duration_t blocking = 0;
  if (dds_qget_reliability(ep.qos, &rel, &blocking))
    w.reliability = rel == DDS_RELIABILITY_RELIABLE ? Reliability::reliable : Reliability::best_effort;
  dds_durability_kind_t dur{};
  if (dds_qget_durability(ep.qos, &dur))
    w.durability = dur == DDS_DURABILITY_VOLATILE ? Durability::volatile_ : Durability::transient_local;
  dds_history_kind_t hist{};
  int32_t depth = 0;
  if (dds_qget_history(ep.qos, &hist, &depth)) w.history_depth = hist == DDS_HISTORY_KEEP_ALL ? 0 : depth;
  dds_ownership_kind_t own{};
  if (dds_qget_ownership(ep.qos, &own))
    w.ownership = own == DDS_OWNERSHIP_EXCLUSIVE ? Ownership::exclusive : Ownership::shared;
  int32_t strength = 0;
  if (dds_qget_ownership_strength(ep.qos, &strength)) w.ownership_strength = strength;
  return w;
}

}  // namespace

void CycloneParticipant::drain_builtin(dds_entity_t reader, bool writers) {
  constexpr int kBatch = 32;
  for (;;) {
    void* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    const int n = check(dds_take(reader, samples, infos, kBatch, kBatch), "read discovery data");
    for (int i = 0; i < n; ++i) {
      const auto* ep = static_cast<const dds_builtintopic_endpoint_t*>(samples[i]);
      const std::string key = guid_text(ep->key);
      const bool own = std::memcmp(ep->participant_key.v, own_guid_.v, 12) == 0;
      if (infos[i].valid_data && infos[i].instance_state == DDS_IST_ALIVE) {
        endpoints_[key] = DiscoveredTopic{ep->topic_name ? ep->topic_name : "", ep->type_name ? ep->type_name : ""};
        if (writers && !own) writers_[key] = discovered_writer(*ep);
      } else if (infos[i].instance_state != DDS_IST_ALIVE) {
        endpoints_.erase(key);
        writers_.erase(key);
      }
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    if (n < kBatch) return;
  }
}

std::vector<DiscoveredTopic> CycloneParticipant::discovered_topics() {
  std::lock_guard lock(discovery_mutex_);
  drain_builtin(builtin_publications_.get(), true);
  drain_builtin(builtin_subscriptions_.get(), false);
  std::vector<DiscoveredTopic> out;
  for (const auto& [guid, t] : endpoints_)
    if (std::find(out.begin(), out.end(), t) == out.end()) out.push_back(t);
  return out;
}

std::vector<DiscoveredWriter> CycloneParticipant::discovered_writers() {
  std::lock_guard lock(discovery_mutex_);
  drain_builtin(builtin_publications_.get(), true);
  drain_builtin(builtin_subscriptions_.get(), false);
  std::vector<DiscoveredWriter> out;
  out.reserve(writers_.size());
  for (const auto& [guid, w] : writers_) out.push_back(w);
  return out;
}

}  // namespace bus::cyclone

namespace bus::detail {
std::shared_ptr<ParticipantBackend> make_cyclone_participant(const ParticipantOptions& options) {
  return std::make_shared<cyclone::CycloneParticipant>(options);
}
}  // namespace bus::detail
