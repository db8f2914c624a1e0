#include <deploy_security/material.hpp>
#include <security/pki.hpp>

#include <stdexcept>

namespace msk::deploy_security {

std::string subject_for(const std::string& name, const std::string& vendor) {
  if (vendor != "cyclone" && vendor != "fastdds") throw std::invalid_argument("unknown vendor '" + vendor + "'");
  const bool high = vendor == "fastdds";
  for (int n = 0;; ++n) {
    std::string subject = "CN=";
    subject += name;
    subject += ",OU=";
    subject += vendor;
    subject += "-";
    subject += std::to_string(n);
    subject += ",O=MSK,C=DE";
    const bool first_bit = (security::subject_digest(subject)[0] & 0x80) != 0;
    if (first_bit == high) return subject;
  }
}

std::vector<Identity> deployment_identities(const deploy::Deployment& d) {
  std::vector<Identity> out;
  for (const auto& s : d.services) out.push_back({s.name, s.vendor, deploy::topic_access(d, s)});
  for (const char* vendor : {"cyclone", "fastdds"}) {
    out.push_back({std::string("launcher-") + vendor, vendor, deploy::launcher_access()});
    out.push_back({std::string("monitor-") + vendor, vendor, deploy::monitor_access()});
  }
  return out;
}

Identity identity_as(const deploy::Deployment& d, const std::string& name, const std::string& role,
                     const std::string& vendor) {
  if (vendor != "cyclone" && vendor != "fastdds") throw std::invalid_argument("unknown vendor '" + vendor + "'");
  if (role == "monitor") return {name, vendor, deploy::monitor_access()};
  if (role == "launcher") return {name, vendor, deploy::launcher_access()};
  if (role == "operator") return {name, vendor, deploy::operator_access()};
  // "msk-bag play": a program and its verb.
  const auto space = role.find(' ');
  deploy::ServiceSpec as{.name = name, .program = role.substr(0, space), .vendor = vendor};
  if (space != std::string::npos) as.args = {role.substr(space + 1)};
  if (deploy::find_program(as.program) == nullptr)
    throw std::invalid_argument("unknown role '" + role + "' (a program, with its verb for msk-bag, monitor, operator or launcher)");
  return {name, vendor, deploy::topic_access(d, as)};
}

Identity find_identity(const deploy::Deployment& d, const std::string& name) {
  for (auto& i : deployment_identities(d))
    if (i.name == name) return i;
  throw std::invalid_argument("deployment '" + d.name + "' has no service or tool identity '" + name + "'");
}

security::Governance governance_for(const deploy::Deployment& d) {
  using security::Protection;
  security::Governance g{.domains = {{d.domain, d.domain}},
                         .discovery = Protection::encrypt,
                         .liveliness = Protection::encrypt,
                         .rtps = Protection::sign};
  // A Cyclone writer of serialized samples (msk-bag play) finds its type's sertype through a
  // private local topic of the same type carrying one empty sample (bus/src/cyclone/endpoints.cpp):
  // any authenticated participant may make one.
  g.topics.push_back({.expression = "msk_sertype_probe_*", .access_controlled = false});
  for (const char* patient : {"model/*", "motion/*", "muscle/*"})
    g.topics.push_back({.expression = patient, .data = Protection::encrypt, .metadata = Protection::encrypt});
  // status/matches names the patient topics its readers read (its key): their protection.
  g.topics.push_back({.expression = "status/matches", .data = Protection::encrypt, .metadata = Protection::encrypt});
  g.topics.push_back({.expression = "status/*", .data = Protection::encrypt, .metadata = Protection::sign});
  g.topics.push_back({.expression = "*", .data = Protection::encrypt, .metadata = Protection::encrypt});
  return g;
}

}  // namespace msk::deploy_security
