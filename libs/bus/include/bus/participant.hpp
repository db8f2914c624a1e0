#pragma once
/// \file A DDS domain participant on either vendor.
#include <bus/detail/backend.hpp>
#include <bus/vendor.hpp>

#include <array>
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <vector>

namespace bus {

/// How to create a participant. Built with designated initialisers.
struct ParticipantOptions {
  Vendor vendor = Vendor::cyclone;
  uint32_t domain = 0;       ///< DDS domain id, 0..232
  std::string name = "msk";  ///< participant name shown in discovery tools
  /// Vendor config file: a Cyclone XML config, or a Fast DDS XML profiles file whose
  /// participant profile is named "msk_participant". Empty: the file $MSK_DDS_CONFIG when
  /// set, else $MSK_DDS_CONFIG_DIR/<vendor>.xml when set, else built-in defaults.
  std::string config_file;
  std::string partition;          ///< every endpoint of the participant joins it; empty: default
  std::chrono::seconds lease{2};  ///< participant lease: how fast peers notice a departure
};

/// Options from the environment: MSK_DDS_VENDOR, MSK_DDS_DOMAIN, MSK_DDS_PARTITION (the
/// config file, MSK_DDS_CONFIG or MSK_DDS_CONFIG_DIR, is looked up when the participant is made).
/// \throws ConfigError on an unknown vendor or a malformed domain.
ParticipantOptions options_from_environment(ParticipantOptions defaults = {});

/// A domain participant. Valid once constructed; writers and readers keep it alive.
class Participant {
 public:
  /// Joins the domain. \throws ConfigError (unknown/unbuilt vendor, unreadable or invalid
  /// config file), VendorError (the vendor refused).
  explicit Participant(const ParticipantOptions& options);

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

  /// The backend; used by the endpoint wrappers.
  const std::shared_ptr<detail::ParticipantBackend>& backend() const noexcept { return backend_; }

 private:
  ParticipantOptions options_;
  std::shared_ptr<detail::ParticipantBackend> backend_;
};

namespace detail {
/// Throws TypeMismatchError if `topic` is known on the domain with a type other than `type_name`.
void check_topic_type(const Participant& participant, const std::string& topic, const std::string& type_name);
/// Throws SampleError naming the topic when a string key of `sample` is longer than the wire allows.
void check_keys(const TypeSupport& type, const void* sample, const std::string& topic);
/// Polls `count()` until it reaches `n` or the timeout passes.
bool wait_for_count(const std::function<size_t()>& count, size_t n, std::chrono::milliseconds timeout);
}  // namespace detail

}  // namespace bus
