// A deployment's security material as msk-security writes it (msk::deploy_security): the
// subjects that decide who starts a cross-vendor handshake, one identity per service
// instance and tool, file modes, documents OpenSSL itself verifies, rotation of one identity.
#include <deploy_security/material.hpp>
#include <security/check.hpp>
#include <security/files.hpp>
#include <security/pki.hpp>

#include <gtest/gtest.h>

#include <sys/stat.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include "support/temp_dir.hpp"
#include "support/text_file.hpp"

namespace {

namespace fs = std::filesystem;
namespace ds = msk::deploy_security;

msk::deploy::Deployment lab() {
  return msk::deploy::parse_deployment(R"(
name: "lab"
domain: 12
service { name: "scaling" program: "msk-scaling" }
service { name: "fusion" program: "msk-fusion" vendor: "fastdds" }
service { name: "wrapping" program: "msk-wrapping" replicas { shards: 2 } }
)",
                                       "/x/lab.textproto", {.check_files = false});
}

class Material : public ::testing::Test {
 protected:
  static unsigned mode(const fs::path& p) {
    struct stat st {};
    return ::stat(p.c_str(), &st) == 0 ? (st.st_mode & 0777) : 0;
  }
  msk::test_data::TempDir tmp_{"msk-material-"};
  fs::path dir_ = tmp_.path() / "sec";
};

TEST(Subjects, CycloneIdentitiesDigestBelowEveryFastDdsOne) {
  for (const char* name : {"scaling", "fusion", "wrapping-1", "wrapping-2", "viewer", "recorder", "monitor-cyclone"}) {
    const auto cyclone = ds::subject_for(name, "cyclone"), fastdds = ds::subject_for(name, "fastdds");
    EXPECT_EQ(msk::security::subject_digest(cyclone)[0] & 0x80, 0) << cyclone;
    EXPECT_EQ(msk::security::subject_digest(fastdds)[0] & 0x80, 0x80) << fastdds;
    EXPECT_TRUE(cyclone.starts_with(std::string("CN=") + name + ",OU=cyclone-")) << cyclone;
  }
  EXPECT_THROW(ds::subject_for("x", "opendds"), std::invalid_argument);
}

TEST_F(Material, EveryInstanceAndToolGetsAnIdentityThatChecks) {
  const auto d = lab();
  ds::create(d, dir_);
  std::set<std::string> names;
  for (const auto& i : ds::deployment_identities(d)) {
    names.insert(i.name);
    const auto files = msk::security::files_in(dir_ / i.name);
    EXPECT_NO_THROW(msk::security::check_security_files(files)) << i.name;
    EXPECT_EQ(mode(files.private_key), 0600u) << i.name;
    EXPECT_EQ(msk::security::Certificate::read_pem(files.identity_certificate).subject(), ds::subject_for(i.name, i.vendor));
  }
  EXPECT_EQ(names, (std::set<std::string>{"scaling", "fusion", "wrapping-1", "wrapping-2", "launcher-cyclone",
                                          "launcher-fastdds", "monitor-cyclone", "monitor-fastdds"}));
  EXPECT_EQ(mode(dir_ / "ca"), 0700u);
  EXPECT_EQ(mode(dir_ / "ca" / "identity_ca.key"), 0600u);
  EXPECT_THROW(ds::create(d, dir_), std::runtime_error) << "the CAs were replaced without --replace";
}

TEST_F(Material, OpenSslVerifiesTheDocumentsAndTheCertificates) {
  ds::create(lab(), dir_);
  const auto f = dir_ / "fusion";
  const std::string quiet = " > /dev/null 2>&1";
  for (const char* doc : {"governance.p7s", "permissions.p7s"})
    EXPECT_EQ(std::system(("openssl smime -verify -text -in " + (f / doc).string() + " -CAfile " +
                           (f / "permissions_ca.pem").string() + quiet)
                              .c_str()),
              0)
        << doc;
  EXPECT_EQ(std::system(("openssl verify -CAfile " + (f / "identity_ca.pem").string() + " " + (f / "cert.pem").string() + quiet).c_str()), 0);
  const std::string permissions = msk::test_data::read_text_file(f / "permissions.p7s");
  EXPECT_NE(permissions.find("<topic>motion/regions</topic>"), std::string::npos);
  EXPECT_EQ(permissions.find("<topic>model/*</topic>\r\n          </topics>\r\n          <partitions><partition>*</partition></partitions>\r\n        </publish>"),
            std::string::npos)
      << "fusion may publish the model";
  const std::string governance = msk::test_data::read_text_file(dir_ / "governance.p7s");
  EXPECT_NE(governance.find("<id>12</id>"), std::string::npos);
  EXPECT_NE(governance.find("<allow_unauthenticated_participants>false"), std::string::npos);
}

TEST_F(Material, RotatingOneIdentityLeavesTheOthersAsTheyWere) {
  const auto d = lab();
  ds::create(d, dir_);
  const auto before = msk::security::Certificate::read_pem(dir_ / "fusion" / "cert.pem").serial();
  const std::string wrapping_cert = msk::test_data::read_text_file(dir_ / "wrapping-1" / "cert.pem"), ca = msk::test_data::read_text_file(dir_ / "ca" / "identity_ca.pem");
  ds::issue(d, dir_, ds::find_identity(d, "fusion"));
  EXPECT_NE(msk::security::Certificate::read_pem(dir_ / "fusion" / "cert.pem").serial(), before);
  EXPECT_NO_THROW(msk::security::check_security_files(msk::security::files_in(dir_ / "fusion")));
  EXPECT_EQ(msk::test_data::read_text_file(dir_ / "wrapping-1" / "cert.pem"), wrapping_cert);
  EXPECT_EQ(msk::test_data::read_text_file(dir_ / "ca" / "identity_ca.pem"), ca);
  EXPECT_THROW(ds::find_identity(d, "nobody"), std::invalid_argument);
}

TEST(Roles, AnIdentityOutsideTheServicesTakesItsRolesPermissions) {
  const auto d = lab();
  EXPECT_EQ(ds::identity_as(d, "ops", "operator", "cyclone").access.publish, std::vector<std::string>{"recorder/control"});
  EXPECT_TRUE(ds::identity_as(d, "mon", "monitor", "fastdds").access.publish.empty());
  const auto player = ds::identity_as(d, "player", "msk-bag play", "cyclone").access.publish;
  EXPECT_NE(std::find(player.begin(), player.end(), "motion/regions"), player.end());
  EXPECT_THROW(ds::identity_as(d, "x", "root", "cyclone"), std::invalid_argument);
}

}  // namespace
