#include "grants.hpp"

#include "time.hpp"

#include <security/files.hpp>

#include <tinyxml2.h>

namespace msk::security::detail {

namespace {

/// The trimmed text of \p parent's child \p name; empty when absent.
std::string child_text(const tinyxml2::XMLElement* parent, const char* name) {
  const tinyxml2::XMLElement* child = parent != nullptr ? parent->FirstChildElement(name) : nullptr;
  const char* text = child != nullptr ? child->GetText() : nullptr;
  if (text == nullptr) return {};
  std::string s(text);
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  return s.substr(first, s.find_last_not_of(" \t\r\n") - first + 1);
}

Grant read_grant(const tinyxml2::XMLElement* element) {
  Grant grant;
  const char* name = element->Attribute("name");
  grant.name = name != nullptr ? name : "";
  grant.subject_name = child_text(element, "subject_name");
  const tinyxml2::XMLElement* validity = element->FirstChildElement("validity");
  grant.not_before_text = child_text(validity, "not_before");
  grant.not_after_text = child_text(validity, "not_after");
  grant.not_before = parse_iso8601_utc(grant.not_before_text);
  grant.not_after = parse_iso8601_utc(grant.not_after_text);
  return grant;
}

const tinyxml2::XMLElement* parse_dds(tinyxml2::XMLDocument& doc, const std::string& xml,
                                      const std::filesystem::path& file, const std::string& what) {
  if (doc.Parse(xml.data(), xml.size()) != tinyxml2::XML_SUCCESS)
    throw SecurityError(file, what + " is not well-formed XML: " + doc.ErrorStr());
  const tinyxml2::XMLElement* root = doc.RootElement();
  if (root == nullptr || std::string(root->Name()) != "dds")
    throw SecurityError(file, what + " has no <dds> root element");
  return root;
}

}  // namespace

std::vector<Grant> read_grants(const std::string& xml, const std::filesystem::path& file) {
  tinyxml2::XMLDocument doc;
  const tinyxml2::XMLElement* root = parse_dds(doc, xml, file, "permissions document");
  const tinyxml2::XMLElement* permissions = root->FirstChildElement("permissions");
  if (permissions == nullptr) throw SecurityError(file, "permissions document has no <dds><permissions> element");
  std::vector<Grant> grants;
  for (const auto* g = permissions->FirstChildElement("grant"); g != nullptr; g = g->NextSiblingElement("grant"))
    grants.push_back(read_grant(g));
  return grants;
}

void check_dds_xml(const std::string& xml, const std::filesystem::path& file, const std::string& what) {
  tinyxml2::XMLDocument doc;
  parse_dds(doc, xml, file, what);
}

}  // namespace msk::security::detail
