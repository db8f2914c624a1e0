// The checks of a participant's security files (see check.hpp).
#include <security/check.hpp>
#include <security/smime.hpp>

#include "file_io.hpp"
#include "grants.hpp"
#include "openssl.hpp"
#include "subject.hpp"
#include "time.hpp"

#include <sys/stat.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <utility>

namespace msk::security {

using namespace detail;
using Clock = std::chrono::system_clock;

namespace {

void check_present(const std::filesystem::path& file, const std::string& role) {
  std::error_code error;
  const auto status = std::filesystem::status(file, error);
  if (!std::filesystem::exists(status)) throw SecurityError(file, role + " not found");
  if (std::filesystem::is_directory(status)) throw SecurityError(file, role + " is a directory, not a file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw SecurityError(file, role + " is not readable: " + std::strerror(errno));
}

void check_all_present(const SecurityFiles& files) {
  const std::array<std::pair<const std::filesystem::path*, const char*>, 6> roles{{
      {&files.identity_ca, "identity CA certificate"},
      {&files.identity_certificate, "identity certificate"},
      {&files.private_key, "private key"},
      {&files.permissions_ca, "permissions CA certificate"},
      {&files.governance, "governance document"},
      {&files.permissions, "permissions document"},
  }};
  for (const auto& [file, role] : roles) {
    if (file->empty()) throw SecurityError(*file, std::string(role) + " not configured (empty path)");
    check_present(*file, role);
  }
}

void check_valid(const Certificate& cert, const std::filesystem::path& file, const std::string& role,
                 Clock::time_point now) {
  const Validity validity = cert.validity();
  if (now < validity.not_before)
    throw SecurityError(file, role + " '" + cert.subject() + "' not valid before " + format_utc(validity.not_before));
  if (now > validity.not_after)
    throw SecurityError(file, role + " '" + cert.subject() + "' expired on " + format_utc(validity.not_after));
}

Certificate read_valid(const std::filesystem::path& file, const std::string& role, Clock::time_point now) {
  Certificate cert = Certificate::read_pem(file);
  check_valid(cert, file, role, now);
  return cert;
}

void check_issued(const Certificate& cert, const Certificate& ca, const SecurityFiles& files) {
  if (cert.issued_by(ca)) return;
  throw SecurityError(files.identity_certificate,
                      "identity certificate '" + cert.subject() + "' is not issued by the identity CA '" +
                          ca.subject() + "' of " + files.identity_ca.string() + " (its issuer is '" +
                          name_string(X509_get_issuer_name(cert.get())) + "')");
}

std::string mode_string(mode_t mode) {
  char buffer[8];
  std::snprintf(buffer, sizeof buffer, "%04o", static_cast<unsigned>(mode & 07777));
  return buffer;
}

void check_key(const std::filesystem::path& file, const Certificate& cert, const SecurityFiles& files) {
  const PrivateKey key = PrivateKey::read_pem(file);
  if (!cert.matches(key))
    throw SecurityError(file, "private key does not belong to certificate " + files.identity_certificate.string() +
                                  " ('" + cert.subject() + "')");
  struct stat st{};
  if (::stat(file.c_str(), &st) != 0) throw SecurityError(file, std::string("cannot stat: ") + std::strerror(errno));
  if ((st.st_mode & 0077) == 0) return;
  const char* what = (st.st_mode & 0044) != 0 ? "readable" : "accessible";
  throw SecurityError(file, std::string("private key is ") + what + " by others (mode " + mode_string(st.st_mode) +
                                "); chmod 600 " + file.string());
}

bool same_subject(const std::string& subject_name, const std::vector<Rdn>& cert_rdns) {
  try {
    return parse_subject(subject_name) == cert_rdns;
  } catch (const std::invalid_argument&) {
    return false;
  }
}

std::string grant_list(const std::vector<Grant>& grants) {
  if (grants.empty()) return "none";
  std::string list;
  for (const Grant& grant : grants) list += (list.empty() ? "" : "; ") + grant.subject_name;
  return list;
}

void check_grant_validity(const Grant& grant, const std::filesystem::path& file, Clock::time_point now) {
  const std::string which = "grant '" + grant.name + "' for '" + grant.subject_name + "'";
  if (!grant.not_before)
    throw SecurityError(file, which + " has no valid <validity><not_before> (ISO 8601 UTC, e.g. "
                                      "2026-12-24T00:00:00), got '" + grant.not_before_text + "'");
  if (!grant.not_after)
    throw SecurityError(file, which + " has no valid <validity><not_after> (ISO 8601 UTC, e.g. "
                                      "2026-12-24T00:00:00), got '" + grant.not_after_text + "'");
  if (now < *grant.not_before) throw SecurityError(file, which + " not valid before " + format_utc(*grant.not_before));
  if (now > *grant.not_after) throw SecurityError(file, which + " expired on " + format_utc(*grant.not_after));
}

void check_grant(const std::string& permissions, const Certificate& cert, const SecurityFiles& files,
                 Clock::time_point now) {
  const std::vector<Grant> grants = read_grants(permissions, files.permissions);
  const std::vector<Rdn> cert_rdns = rdns_of(X509_get_subject_name(cert.get()));
  for (const Grant& grant : grants)
    if (same_subject(grant.subject_name, cert_rdns)) return check_grant_validity(grant, files.permissions, now);
  throw SecurityError(files.permissions, "permissions have no grant for subject '" + cert.subject() +
                                             "' of certificate " + files.identity_certificate.string() +
                                             " (grants: " + grant_list(grants) + ")");
}

}  // namespace

std::string read_signed_document(const std::filesystem::path& file, const Certificate& ca, Clock::time_point at) {
  return verify_smime(read_file(file), ca, file, at);
}

void check_security_files(const SecurityFiles& files, Clock::time_point now) {
  check_all_present(files);
  const Certificate identity_ca = read_valid(files.identity_ca, "identity CA certificate", now);
  const Certificate permissions_ca = read_valid(files.permissions_ca, "permissions CA certificate", now);
  const Certificate cert = Certificate::read_pem(files.identity_certificate);
  check_issued(cert, identity_ca, files);
  check_valid(cert, files.identity_certificate, "identity certificate", now);
  check_key(files.private_key, cert, files);
  check_dds_xml(read_signed_document(files.governance, permissions_ca, now), files.governance, "governance document");
  const std::string permissions = read_signed_document(files.permissions, permissions_ca, now);
  check_grant(permissions, cert, files, now);
}

}  // namespace msk::security
