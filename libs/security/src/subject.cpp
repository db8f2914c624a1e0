#include "subject.hpp"

#include <openssl/objects.h>

#include <algorithm>
#include <new>
#include <stdexcept>
#include <string_view>

namespace msk::security::detail {

namespace {

std::string_view trim(std::string_view s) {
  const auto first = s.find_first_not_of(" \t");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t");
  return s.substr(first, last - first + 1);
}

[[noreturn]] void reject(const std::string& subject, const std::string& why) {
  throw std::invalid_argument("malformed subject name '" + subject + "': " + why);
}

Rdn parse_rdn(std::string_view part, const std::string& subject) {
  const auto eq = part.find('=');
  if (eq == std::string_view::npos) reject(subject, "'" + std::string(part) + "' has no '='");
  const std::string type(trim(part.substr(0, eq)));
  const std::string value(trim(part.substr(eq + 1)));
  if (type.empty() || value.empty()) reject(subject, "empty attribute type or value in '" + std::string(part) + "'");
  const int nid = OBJ_txt2nid(type.c_str());
  if (nid == NID_undef) {
    clear_openssl_errors();
    reject(subject, "unknown attribute type '" + type + "'");
  }
  return Rdn{nid, value};
}

}  // namespace

std::vector<Rdn> parse_subject(const std::string& subject) {
  if (trim(subject).empty()) reject(subject, "empty");
  if (subject.find_first_of("\\+\"") != std::string::npos)
    reject(subject, "escapes, quotes and multi-valued RDNs ('\\', '\"', '+') are not supported");
  std::vector<Rdn> rdns;
  std::string_view rest = subject;
  for (;;) {
    const auto comma = rest.find(',');
    rdns.push_back(parse_rdn(rest.substr(0, comma), subject));
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  return rdns;
}

std::vector<Rdn> rdns_of(const X509_NAME* name) {
  std::vector<Rdn> rdns;
  for (int i = X509_NAME_entry_count(name) - 1; i >= 0; --i) {
    const X509_NAME_ENTRY* entry = X509_NAME_get_entry(name, i);
    unsigned char* utf8 = nullptr;
    const int length = ASN1_STRING_to_UTF8(&utf8, X509_NAME_ENTRY_get_data(entry));
    std::string value = length >= 0 ? std::string(reinterpret_cast<const char*>(utf8), length) : std::string();
    OPENSSL_free(utf8);
    rdns.push_back(Rdn{OBJ_obj2nid(X509_NAME_ENTRY_get_object(entry)), std::move(value)});
  }
  return rdns;
}

X509NamePtr make_name(const std::string& subject) {
  std::vector<Rdn> rdns = parse_subject(subject);
  X509NamePtr name(X509_NAME_new());
  if (!name) throw std::bad_alloc();
  std::reverse(rdns.begin(), rdns.end());
  for (const Rdn& rdn : rdns) {
    const auto* bytes = reinterpret_cast<const unsigned char*>(rdn.value.data());
    if (X509_NAME_add_entry_by_NID(name.get(), rdn.nid, MBSTRING_UTF8, bytes, static_cast<int>(rdn.value.size()),
                                   -1, 0) != 1)
      reject(subject, "value '" + rdn.value + "' rejected: " + openssl_error());
  }
  return name;
}

std::string name_string(const X509_NAME* name) {
  BioPtr bio = memory_bio();
  if (X509_NAME_print_ex(bio.get(), name, 0, XN_FLAG_RFC2253) < 0) return {};
  return bio_contents(bio.get());
}

}  // namespace msk::security::detail
