#include <security/documents.hpp>

#include <ctime>
#include <sstream>
#include <stdexcept>

namespace msk::security {
namespace {

std::string escaped(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

void write_domains(std::ostream& out, const std::vector<DomainRange>& domains, const char* indent) {
  out << indent << "<domains>\n";
  for (const auto& d : domains) {
    if (d.min == d.max)
      out << indent << "  <id>" << d.min << "</id>\n";
    else
      out << indent << "  <id_range><min>" << d.min << "</min><max>" << d.max << "</max></id_range>\n";
  }
  out << indent << "</domains>\n";
}

const char* flag(bool on) { return on ? "true" : "false"; }

void write_topic_rule(std::ostream& out, const TopicRule& rule, bool discovery_protected) {
  if (rule.expression.empty()) throw std::invalid_argument("governance: a topic rule has an empty topic expression");
  out << "        <topic_rule>\n"
      << "          <topic_expression>" << escaped(rule.expression) << "</topic_expression>\n"
      << "          <enable_discovery_protection>" << flag(discovery_protected) << "</enable_discovery_protection>\n"
      << "          <enable_liveliness_protection>" << flag(discovery_protected) << "</enable_liveliness_protection>\n"
      << "          <enable_read_access_control>" << flag(rule.access_controlled) << "</enable_read_access_control>\n"
      << "          <enable_write_access_control>" << flag(rule.access_controlled) << "</enable_write_access_control>\n"
      << "          <metadata_protection_kind>" << to_string(rule.metadata) << "</metadata_protection_kind>\n"
      << "          <data_protection_kind>" << to_string(rule.data) << "</data_protection_kind>\n"
      << "        </topic_rule>\n";
}

// Partitions isolate runs and tests; they are not a security boundary (the domain is), so a
// grant allows every partition, the default (empty) one included.
void write_criteria(std::ostream& out, const char* element, const std::vector<std::string>& topics) {
  if (topics.empty()) return;
  out << "        <" << element << ">\n          <topics>\n";
  for (const auto& t : topics) out << "            <topic>" << escaped(t) << "</topic>\n";
  out << "          </topics>\n          <partitions><partition>*</partition></partitions>\n"
      << "        </" << element << ">\n";
}

}  // namespace

const char* to_string(Protection protection) noexcept {
  switch (protection) {
    case Protection::none: return "NONE";
    case Protection::sign: return "SIGN";
    case Protection::encrypt: return "ENCRYPT";
  }
  return "NONE";
}

std::string xml_time(std::chrono::system_clock::time_point time) {
  const std::time_t t = std::chrono::system_clock::to_time_t(time);
  std::tm utc{};
  gmtime_r(&t, &utc);
  char text[32];
  std::strftime(text, sizeof text, "%Y-%m-%dT%H:%M:%S", &utc);
  return text;
}

std::string governance_xml(const Governance& g) {
  if (g.domains.empty()) throw std::invalid_argument("governance: no domain");
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_governance.xsd\">\n"
      << "  <domain_access_rules>\n    <domain_rule>\n";
  write_domains(out, g.domains, "      ");
  out << "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
      << "      <enable_join_access_control>true</enable_join_access_control>\n"
      << "      <discovery_protection_kind>" << to_string(g.discovery) << "</discovery_protection_kind>\n"
      << "      <liveliness_protection_kind>" << to_string(g.liveliness) << "</liveliness_protection_kind>\n"
      << "      <rtps_protection_kind>" << to_string(g.rtps) << "</rtps_protection_kind>\n"
      << "      <topic_access_rules>\n";
  for (const auto& rule : g.topics) write_topic_rule(out, rule, g.discovery != Protection::none);
  out << "      </topic_access_rules>\n    </domain_rule>\n  </domain_access_rules>\n</dds>\n";
  return out.str();
}

std::string permissions_xml(const std::vector<Grant>& grants) {
  std::ostringstream out;
  out << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" "
         "xsi:noNamespaceSchemaLocation=\"http://www.omg.org/spec/DDS-SECURITY/20170901/omg_shared_ca_permissions.xsd\">\n"
      << "  <permissions>\n";
  for (const auto& g : grants) {
    if (g.subject.empty()) throw std::invalid_argument("permissions: grant '" + g.name + "' has no subject");
    if (g.domains.empty()) throw std::invalid_argument("permissions: grant '" + g.name + "' has no domain");
    out << "    <grant name=\"" << escaped(g.name) << "\">\n"
        << "      <subject_name>" << escaped(g.subject) << "</subject_name>\n"
        << "      <validity>\n        <not_before>" << xml_time(g.not_before) << "</not_before>\n"
        << "        <not_after>" << xml_time(g.not_after) << "</not_after>\n      </validity>\n"
        << "      <allow_rule>\n";
    write_domains(out, g.domains, "        ");
    write_criteria(out, "publish", g.publish);
    write_criteria(out, "subscribe", g.subscribe);
    out << "      </allow_rule>\n      <default>DENY</default>\n    </grant>\n";
  }
  out << "  </permissions>\n</dds>\n";
  return out.str();
}

}  // namespace msk::security
