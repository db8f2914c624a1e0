#pragma once
/// \file Subject (distinguished name) strings as DDS permissions documents write them,
/// "CN=fusion,OU=c17,O=MSK,C=DE": RDNs comma-separated, most specific first (RFC 4514).
/// Private to msk_security.
#include "openssl.hpp"

#include <string>
#include <vector>

namespace msk::security::detail {

/// One single-valued RDN: the attribute (an OpenSSL NID, so "CN" and "commonName" agree) and
/// its value (UTF-8).
struct Rdn {
  int nid;
  std::string value;
  bool operator==(const Rdn&) const = default;
};

/// The RDNs of \p subject, most specific first, each type and value trimmed of spaces around
/// '=' and ','. Throws std::invalid_argument naming the string when it is empty, an RDN lacks
/// '=', a type or value is empty, the type is unknown to OpenSSL, or it holds '\\', '+' or '"'
/// (escapes and multi-valued RDNs are not supported).
std::vector<Rdn> parse_subject(const std::string& subject);

/// The RDNs of \p name, most specific first (the reverse of its DER order).
std::vector<Rdn> rdns_of(const X509_NAME* name);

/// The X509_NAME of \p subject: DER order is the reverse of the string's, so "CN=a,O=b,C=DE"
/// encodes C, O, CN. Throws std::invalid_argument as parse_subject does.
X509NamePtr make_name(const std::string& subject);

/// \p name as RFC 4514 (X509_NAME_print_ex with XN_FLAG_RFC2253), e.g. "CN=fusion,O=MSK,C=DE".
std::string name_string(const X509_NAME* name);

}  // namespace msk::security::detail
