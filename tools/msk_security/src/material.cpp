#include <deploy_security/material.hpp>
#include <security/files.hpp>
#include <security/pki.hpp>
#include <security/smime.hpp>

#include <fstream>
#include <stdexcept>

namespace msk::deploy_security {
namespace fs = std::filesystem;
namespace {

constexpr const char* kIdentityCa = "CN=MSK identity CA,O=MSK,C=DE";
constexpr const char* kPermissionsCa = "CN=MSK permissions CA,O=MSK,C=DE";

void write_text(const fs::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out << text;
  if (!out.flush()) throw std::runtime_error("cannot write '" + path.string() + "'");
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw security::SecurityError(path, "cannot read");
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

struct Authority {
  security::Certificate certificate;
  security::PrivateKey key;
};

Authority read_authority(const fs::path& ca_dir, const char* stem) {
  return {security::Certificate::read_pem(ca_dir / (std::string(stem) + ".pem")),
          security::PrivateKey::read_pem(ca_dir / (std::string(stem) + ".key"))};
}

Authority make_authority(const fs::path& ca_dir, const char* stem, const char* subject, std::chrono::hours life) {
  auto key = security::PrivateKey::generate();
  auto cert = security::make_ca(key, subject, security::valid_for(life));
  key.write_pem(ca_dir / (std::string(stem) + ".key"));
  cert.write_pem(ca_dir / (std::string(stem) + ".pem"));
  return {std::move(cert), std::move(key)};
}

}  // namespace

void create(const deploy::Deployment& d, const fs::path& dir, const Lifetime& lifetime, bool replace) {
  const fs::path ca_dir = dir / "ca";
  if (fs::exists(ca_dir) && !replace)
    throw std::runtime_error("'" + ca_dir.string() + "' exists: the deployment already has its CAs (rotate an "
                             "identity with `msk-security rotate`, or pass --replace to start over)");
  fs::create_directories(ca_dir);
  fs::permissions(ca_dir, fs::perms::owner_all, fs::perm_options::replace);
  make_authority(ca_dir, "identity_ca", kIdentityCa, lifetime.authorities);
  const auto permissions = make_authority(ca_dir, "permissions_ca", kPermissionsCa, lifetime.authorities);
  write_text(dir / "governance.p7s",
             security::sign_smime(security::governance_xml(governance_for(d)), permissions.certificate, permissions.key));
  for (const auto& identity : deployment_identities(d)) issue(d, dir, identity, lifetime);
}

void issue(const deploy::Deployment& d, const fs::path& dir, const Identity& identity, const Lifetime& lifetime) {
  const fs::path ca_dir = dir / "ca";
  const auto idca = read_authority(ca_dir, "identity_ca");
  const auto pca = read_authority(ca_dir, "permissions_ca");
  const fs::path out = dir / identity.name;
  fs::create_directories(out);
  const auto files = security::files_in(out);
  const std::string subject = subject_for(identity.name, identity.vendor);
  const auto validity = security::valid_for(lifetime.identities);
  auto key = security::PrivateKey::generate();
  security::issue_certificate(idca.certificate, idca.key, key, subject, validity).write_pem(files.identity_certificate);
  key.write_pem(files.private_key);
  idca.certificate.write_pem(files.identity_ca);
  pca.certificate.write_pem(files.permissions_ca);
  write_text(files.governance, read_text(dir / "governance.p7s"));
  const security::Grant grant{.name = identity.name,
                              .subject = subject,
                              .not_before = validity.not_before,
                              .not_after = validity.not_after,
                              .domains = {{d.domain, d.domain}},
                              .publish = identity.access.publish,
                              .subscribe = identity.access.subscribe};
  write_text(files.permissions, security::sign_smime(security::permissions_xml({grant}), pca.certificate, pca.key));
}

}  // namespace msk::deploy_security
