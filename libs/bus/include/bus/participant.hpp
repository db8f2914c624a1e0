#pragma once
/// \file A DDS domain participant on either vendor.
#include <bus/detail/backend.hpp>
#include <bus/qos.hpp>
#include <bus/vendor.hpp>
#include <security/files.hpp>

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace bus {

/// How a participant's per-frame streams (QosProfile::stream) behave.
enum class StreamMode {
  /// Keep-last: a reader too slow for the stream loses the oldest frames (it counts them from
  /// the frame indices), and no reader ever holds a writer up.
  live,
  /// Keep-all: nothing is lost; a writer waits for room (a slow reader slows the source).
  /// Replays and trial analysis.
  lossless,
};

/// "live" or "lossless".
const char* to_string(StreamMode mode) noexcept;
/// \throws ConfigError for anything but "live" or "lossless".
StreamMode parse_stream_mode(std::string_view name);
/// "shared" or "exclusive" and back. \throws ConfigError for anything else.
const char* to_string(Ownership ownership) noexcept;
Ownership parse_ownership(std::string_view name);

/// The per-frame stream settings of a participant. Every participant of a deployment takes
/// the same mode and ownership kind (the kind must match between writers and readers).
struct StreamSettings {
  StreamMode mode = StreamMode::live;
  /// Exclusive in a deployment with hot standbys: readers take each instance from its
  /// strongest live writer. Shared otherwise: a restarted service's writer is taken at once,
  /// where under exclusive ownership readers first wait out the dead one's lease.
  Ownership ownership = Ownership::shared;
  /// Ownership strength of its stream writers: readers take each instance from the strongest
  /// live writer (a failover primary is stronger than its standby).
  int32_t ownership_strength = 0;
  /// Liveliness lease of its stream writers: how long after a crash readers give the
  /// instances to the next strongest writer. 0: the participant lease.
  std::chrono::milliseconds lease{0};
};

/// How to create a participant. Built with designated initialisers.
struct ParticipantOptions {
  Vendor vendor = Vendor::cyclone;
  uint32_t domain = 0;       ///< DDS domain id, 0..232
  std::string name = "msk";  ///< participant name shown in discovery tools
  /// Vendor config file: a Cyclone XML config, or a Fast DDS XML profiles file whose
  /// participant profile is named "msk_participant". Empty: the file $MSK_DDS_CONFIG when
  /// set, else $MSK_DDS_CONFIG_DIR/<vendor>.xml when set, else built-in defaults.
  std::string config_file;
  std::string partition;  ///< every endpoint of the participant joins it; empty: default
  /// Participant lease: how fast peers notice a departure (a crash). A failover replica's
  /// (streams.lease set) is at most its stream lease: a reader that tracks writers by their
  /// participant only (Fast DDS under exclusive ownership) hands over as soon.
  std::chrono::milliseconds lease{2000};
  StreamSettings streams;  ///< per-frame streams: mode, ownership strength, lease
  /// DDS Security (builtin PKI-DH authentication, Access-Permissions, AES-GCM-GMAC on both
  /// vendors): the identity's files, checked before the participant is made. Not enabled():
  /// an unsecured participant, which authenticates with nobody secured.
  msk::security::SecurityFiles security;
};

/// The lease a participant made with `options` announces: options.lease, at most the stream
/// lease when one is set.
std::chrono::milliseconds participant_lease(const ParticipantOptions& options) noexcept;

/// Options from the environment: MSK_DDS_VENDOR, MSK_DDS_DOMAIN, MSK_DDS_PARTITION,
/// MSK_STREAM_MODE (live, lossless), MSK_STREAM_OWNERSHIP (shared, exclusive),
/// MSK_OWNERSHIP_STRENGTH, MSK_STREAM_LEASE_MS, MSK_DDS_SECURITY (an identity folder as
/// msk-security writes it; see msk::security::files_in) (the config
/// file, MSK_DDS_CONFIG or MSK_DDS_CONFIG_DIR, is looked up when the participant is made).
/// \throws ConfigError on an unknown vendor or mode, or a malformed number.
ParticipantOptions options_from_environment(ParticipantOptions defaults = {});

/// A domain participant. Valid once constructed; writers and readers keep it alive.
class Participant {
 public:
  /// Joins the domain. \throws ConfigError (unknown/unbuilt vendor, unreadable or invalid
  /// config file; security files missing, expired, not signed by their CA or not matching
  /// each other, naming the file), VendorError (the vendor refused).
  explicit Participant(ParticipantOptions options);

  Vendor vendor() const noexcept { return backend_->vendor(); }
  const ParticipantOptions& options() const noexcept { return options_; }

  /// Topics (with type names) of every endpoint discovered on the domain so far.
  std::vector<DiscoveredTopic> discovered_topics() const { return backend_->discovered_topics(); }

  /// The GUID prefix of this participant's writers (the first 12 bytes of their WriterGuid).
  std::array<uint8_t, 12> guid_prefix() const { return backend_->guid_prefix(); }

  /// Data writers of other participants discovered so far, with their announced QoS.
  std::vector<DiscoveredWriter> discovered_writers() const { return backend_->discovered_writers(); }

  /// Waits until a topic named `topic` has been discovered; returns its type names
  /// (empty on timeout).
  std::vector<std::string> wait_for_topic(const std::string& topic, std::chrono::milliseconds timeout) const;

  /// `qos` as this participant's endpoints apply it: a frame stream's history and ownership
  /// kind, and its writers' ownership strength and lease (where not set in `qos`), from
  /// options().streams.
  QosSettings endpoint_qos(QosSettings qos, bool writer) const noexcept;

  /// The backend; used by the endpoint wrappers.
  const std::shared_ptr<detail::ParticipantBackend>& backend() const noexcept { return backend_; }

 private:
  ParticipantOptions options_;
  std::shared_ptr<detail::ParticipantBackend> backend_;
};

namespace detail {
/// Throws TypeMismatchError if `topic` is known on the domain with a type other than `type_name`.
void check_topic_type(const Participant& participant, const std::string& topic, const std::string& type_name);
/// participant.backend() once check_topic_type() has passed: what a typed endpoint's member
/// initialisers start from, so the type is checked before the endpoint is created.
const std::shared_ptr<ParticipantBackend>& checked_backend(const Participant& participant, const std::string& topic,
                                                           const std::string& type_name);
/// Throws SampleError naming the topic when a string key of `sample` is longer than the wire allows.
void check_keys(const TypeSupport& type, const void* sample, const std::string& topic);
class Signal;
/// Waits until `count()` reaches `n` or the timeout passes, looking again each time `changed`
/// is raised (the vendor's matched or discovery listener); true if it reached `n`.
bool wait_for_count(const Signal& changed, const std::function<size_t()>& count, size_t n,
                    std::chrono::milliseconds timeout);
}  // namespace detail

}  // namespace bus
