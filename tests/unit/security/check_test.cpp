// check_security_files on a good identity folder, and on each way one can be broken: the
// error must name the offending file and say what is wrong.
#include <security/check.hpp>
#include <security/files.hpp>
#include <security/pki.hpp>
#include <security/smime.hpp>

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <ctime>
#include <fstream>
#include <sstream>

#include "support/temp_dir.hpp"
#include "support/text_file.hpp"

namespace msk::security {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;
using Clock = std::chrono::system_clock;

const std::string kSubject = "CN=fusion,OU=c17,O=MSK,C=DE";

/// A fresh directory for one test, removed with everything in it.
using msk::test_data::TempDir;

using msk::test_data::read_text_file;
using msk::test_data::write_text_file;

std::string iso8601(Clock::time_point t) {
  const std::time_t seconds = Clock::to_time_t(t);
  std::tm tm{};
  gmtime_r(&seconds, &tm);
  char buffer[32];
  return std::string(buffer, std::strftime(buffer, sizeof buffer, "%Y-%m-%dT%H:%M:%S", &tm));
}

std::string permissions_xml(const std::string& subject, Clock::time_point not_before, Clock::time_point not_after,
                            const std::string& zone = "") {
  return "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
         "<dds xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\">\n  <permissions>\n"
         "    <grant name=\"other\">\n      <subject_name>CN=wrapping,OU=c17,O=MSK,C=DE</subject_name>\n"
         "      <validity><not_before>2020-01-01T00:00:00</not_before><not_after>2099-01-01T00:00:00</not_after>"
         "</validity>\n      <default>DENY</default>\n    </grant>\n"
         "    <grant name=\"this\">\n      <subject_name>" + subject + "</subject_name>\n"
         "      <validity>\n        <not_before>" + iso8601(not_before) + zone + "</not_before>\n"
         "        <not_after>" + iso8601(not_after) + zone + "</not_after>\n      </validity>\n"
         "      <allow_rule><domains><id>0</id></domains><publish><topics><topic>*</topic></topics></publish>"
         "</allow_rule>\n      <default>DENY</default>\n    </grant>\n  </permissions>\n</dds>\n";
}

const std::string kGovernance =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<dds>\n  <domain_access_rules>\n    <domain_rule>\n"
    "      <domains><id>0</id></domains>\n"
    "      <allow_unauthenticated_participants>false</allow_unauthenticated_participants>\n"
    "      <enable_join_access_control>true</enable_join_access_control>\n"
    "      <discovery_protection_kind>ENCRYPT</discovery_protection_kind>\n"
    "      <liveliness_protection_kind>ENCRYPT</liveliness_protection_kind>\n"
    "      <rtps_protection_kind>ENCRYPT</rtps_protection_kind>\n"
    "      <topic_access_rules><topic_rule><topic_expression>*</topic_expression>"
    "<enable_discovery_protection>true</enable_discovery_protection>"
    "<enable_liveliness_protection>true</enable_liveliness_protection>"
    "<enable_read_access_control>true</enable_read_access_control>"
    "<enable_write_access_control>true</enable_write_access_control>"
    "<metadata_protection_kind>ENCRYPT</metadata_protection_kind>"
    "<data_protection_kind>ENCRYPT</data_protection_kind></topic_rule></topic_access_rules>\n"
    "    </domain_rule>\n  </domain_access_rules>\n</dds>\n";

/// A complete, good identity folder; each test breaks one thing.
struct Check : ::testing::Test {
  TempDir dir;
  SecurityFiles files = files_in(dir.path());
  Clock::time_point now = Clock::now();
  PrivateKey identity_ca_key = PrivateKey::generate();
  Certificate identity_ca = make_ca(identity_ca_key, "CN=MSK Identity CA,O=MSK,C=DE", valid_for(24h * 365, now - 1h));
  PrivateKey permissions_ca_key = PrivateKey::generate();
  Certificate permissions_ca =
      make_ca(permissions_ca_key, "CN=MSK Permissions CA,O=MSK,C=DE", valid_for(24h * 365, now - 1h));
  PrivateKey key = PrivateKey::generate();

  void SetUp() override {
    identity_ca.write_pem(files.identity_ca);
    permissions_ca.write_pem(files.permissions_ca);
    key.write_pem(files.private_key);
    write_certificate(valid_for(24h * 30, now - 1h));
    write_text_file(files.governance, sign_smime(kGovernance, permissions_ca, permissions_ca_key));
    write_permissions(kSubject, now - 1h, now + 24h * 30);
  }

  void write_certificate(const Validity& validity) {
    issue_certificate(identity_ca, identity_ca_key, key, kSubject, validity).write_pem(files.identity_certificate);
  }

  void write_permissions(const std::string& subject, Clock::time_point from, Clock::time_point to,
                         const std::string& zone = "") {
    write_text_file(files.permissions, sign_smime(permissions_xml(subject, from, to, zone), permissions_ca, permissions_ca_key));
  }

  /// check_security_files fails naming \p file, its message containing \p text.
  void expect_failure(const fs::path& file, const std::string& text, Clock::time_point at = Clock::now()) {
    try {
      check_security_files(files, at);
      ADD_FAILURE() << "no error; expected " << file << ": ..." << text;
    } catch (const SecurityError& e) {
      EXPECT_EQ(e.file(), file) << e.what();
      EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind(file.string() + ": ", 0), 0u) << e.what();
    }
  }
};

TEST_F(Check, GoodFolderPasses) {
  EXPECT_NO_THROW(check_security_files(files));
  EXPECT_EQ(read_signed_document(files.governance, permissions_ca), kGovernance);
}

TEST_F(Check, SubjectNamesCompareAsNamesAndTimesMayEndInZ) {
  write_permissions(" CN = fusion , OU=c17,O=MSK , C=DE", now - 1h, now + 1h, "Z");
  EXPECT_NO_THROW(check_security_files(files));
}

TEST_F(Check, MissingFileIsNamedWithItsRole) {
  const std::vector<std::pair<fs::path, std::string>> roles{
      {files.identity_ca, "identity CA certificate not found"},
      {files.identity_certificate, "identity certificate not found"},
      {files.private_key, "private key not found"},
      {files.permissions_ca, "permissions CA certificate not found"},
      {files.governance, "governance document not found"},
      {files.permissions, "permissions document not found"}};
  for (const auto& [file, message] : roles) {
    const fs::path kept = dir.path() / "kept";
    fs::rename(file, kept);
    expect_failure(file, message);
    fs::rename(kept, file);
  }
}

TEST_F(Check, ExpiredOrNotYetValidCertificate) {
  write_certificate(Validity{now - 48h, now - 24h});
  expect_failure(files.identity_certificate, "identity certificate 'CN=fusion,OU=c17,O=MSK,C=DE' expired on ");
  write_certificate(Validity{now + 24h, now + 48h});
  expect_failure(files.identity_certificate, "not valid before ");
}

TEST_F(Check, ExpiredCaAtALaterTime) {
  expect_failure(files.identity_ca, "identity CA certificate 'CN=MSK Identity CA,O=MSK,C=DE' expired on ",
                 now + 24h * 400);
}

TEST_F(Check, ExpiryMessageGivesTheTimeInUtc) {
  const Clock::time_point expiry = Clock::from_time_t(1767348000);  // 2026-01-02 10:00:00 UTC
  const Validity around{expiry - 24h * 30, expiry + 24h * 30};     // CAs valid then, whatever the clock says
  identity_ca = make_ca(identity_ca_key, identity_ca.subject(), around);
  identity_ca.write_pem(files.identity_ca);
  make_ca(permissions_ca_key, permissions_ca.subject(), around).write_pem(files.permissions_ca);
  write_certificate(Validity{expiry - 24h, expiry});
  expect_failure(files.identity_certificate, "expired on 2026-01-02 10:00:00 UTC", expiry + 1s);
}

TEST_F(Check, CertificateOfAnotherCa) {
  const PrivateKey other_key = PrivateKey::generate();
  const Certificate other = make_ca(other_key, "CN=Other CA,O=MSK,C=DE", valid_for(24h, now - 1h));
  issue_certificate(other, other_key, key, kSubject, valid_for(24h, now - 1h)).write_pem(files.identity_certificate);
  expect_failure(files.identity_certificate, "is not issued by the identity CA 'CN=MSK Identity CA,O=MSK,C=DE'");
}

TEST_F(Check, KeyOfAnotherIdentity) {
  PrivateKey::generate().write_pem(files.private_key);
  expect_failure(files.private_key, "private key does not belong to certificate " + files.identity_certificate.string());
}

TEST_F(Check, KeyReadableByOthers) {
  ASSERT_EQ(::chmod(files.private_key.c_str(), 0644), 0);
  expect_failure(files.private_key, "private key is readable by others (mode 0644); chmod 600");
}

TEST_F(Check, PermissionsSignedByAnotherCa) {
  const PrivateKey other_key = PrivateKey::generate();
  const Certificate other = make_ca(other_key, "CN=Other CA,O=MSK,C=DE", valid_for(24h, now - 1h));
  write_text_file(files.permissions, sign_smime(permissions_xml(kSubject, now - 1h, now + 1h), other, other_key));
  expect_failure(files.permissions,
                 "signature does not verify against the permissions CA CN=MSK Permissions CA,O=MSK,C=DE");
}

TEST_F(Check, GovernanceSignedByAnotherCa) {
  const PrivateKey other_key = PrivateKey::generate();
  const Certificate other = make_ca(other_key, "CN=Other CA,O=MSK,C=DE", valid_for(24h, now - 1h));
  write_text_file(files.governance, sign_smime(kGovernance, other, other_key));
  expect_failure(files.governance, "signature does not verify against the permissions CA");
}

TEST_F(Check, TamperedPermissions) {
  std::string smime = read_text_file(files.permissions);
  const auto at = smime.find("<default>DENY</default>\r\n    </grant>\r\n  </permissions>");
  ASSERT_NE(at, std::string::npos);
  smime.replace(at, 23, "<default>ALLOW</default>");
  write_text_file(files.permissions, smime);
  expect_failure(files.permissions, "signature does not verify against the permissions CA");
}

TEST_F(Check, PermissionsNotSmime) {
  write_text_file(files.permissions, permissions_xml(kSubject, now - 1h, now + 1h));
  expect_failure(files.permissions, "not an S/MIME document");
}

TEST_F(Check, PermissionsForAnotherSubject) {
  write_permissions("CN=fibres,OU=c17,O=MSK,C=DE", now - 1h, now + 1h);
  expect_failure(files.permissions, "permissions have no grant for subject 'CN=fusion,OU=c17,O=MSK,C=DE' of "
                                    "certificate " + files.identity_certificate.string() +
                                        " (grants: CN=wrapping,OU=c17,O=MSK,C=DE; CN=fibres,OU=c17,O=MSK,C=DE)");
  write_permissions("OU=c17,CN=fusion,O=MSK,C=DE", now - 1h, now + 1h);  // same RDNs, another order
  expect_failure(files.permissions, "permissions have no grant for subject");
}

TEST_F(Check, GrantExpiredOrNotYetValid) {
  write_permissions(kSubject, now - 48h, now - 24h);
  expect_failure(files.permissions, "grant 'this' for 'CN=fusion,OU=c17,O=MSK,C=DE' expired on ");
  write_permissions(kSubject, now + 24h, now + 48h);
  expect_failure(files.permissions, "not valid before ");
}

}  // namespace
}  // namespace msk::security
