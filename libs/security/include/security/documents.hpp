#pragma once
/// \file The governance and permissions documents of DDS Security 1.1's builtin
/// Access-Permissions plugin (the OMG schemas omg_shared_ca_governance.xsd and
/// omg_shared_ca_permissions.xsd), written as XML before they are signed.
#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace msk::security {

/// How the data, or the metadata (submessages and discovery), of a topic or of a whole domain
/// is protected on the wire.
enum class Protection { none, sign, encrypt };

/// "NONE", "SIGN" or "ENCRYPT", as the governance schema spells them.
const char* to_string(Protection protection) noexcept;

/// A run of DDS domain ids, both ends included.
struct DomainRange {
  uint32_t min = 0;
  uint32_t max = 0;
};

/// The protection of the topics matching `expression` (fnmatch pattern on the topic name).
struct TopicRule {
  std::string expression;             ///< "model/*"; rules are tried in order, the first match wins
  Protection data = Protection::encrypt;      ///< the samples' payload
  Protection metadata = Protection::encrypt;  ///< the submessages (sequence numbers, heartbeats)
  bool access_controlled = true;      ///< readers and writers need a permission (read and write)
};

/// The governance: who may join and how everything is protected, per domain.
struct Governance {
  std::vector<DomainRange> domains;
  /// Discovery (SEDP), liveliness and whole-message (RTPS) protection of the domain.
  Protection discovery = Protection::encrypt;
  Protection liveliness = Protection::encrypt;
  Protection rtps = Protection::sign;
  std::vector<TopicRule> topics;  ///< the last should be "*", the default
};

/// The permissions of one identity: one grant, denying whatever it does not allow.
struct Grant {
  std::string name;     ///< names the grant, e.g. the service instance
  std::string subject;  ///< the identity certificate's subject, "CN=fusion,OU=c3,O=MSK,C=DE"
  std::chrono::system_clock::time_point not_before, not_after;
  std::vector<DomainRange> domains;
  std::vector<std::string> publish;    ///< topics it may write (fnmatch patterns)
  std::vector<std::string> subscribe;  ///< topics it may read (fnmatch patterns)
};

/// The governance document. \pre governance.domains is not empty.
/// \throws std::invalid_argument when it is, or when a topic expression is empty.
std::string governance_xml(const Governance& governance);

/// The permissions document of `grants` (one per identity; a file may hold several).
/// \pre every grant has a subject and a domain; \throws std::invalid_argument otherwise.
std::string permissions_xml(const std::vector<Grant>& grants);

/// `time` as the permissions schema writes it: "2026-12-24T14:03:00" in UTC.
std::string xml_time(std::chrono::system_clock::time_point time);

}  // namespace msk::security
