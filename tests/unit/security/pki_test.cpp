// Keys, certificates, subject names and digests, and S/MIME signatures, with real OpenSSL
// (also its command line tool, /usr/bin/openssl, for what DDS vendors will run over them).
#include <security/files.hpp>
#include <security/pki.hpp>
#include <security/smime.hpp>

#include <gtest/gtest.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "support/temp_dir.hpp"
#include "support/text_file.hpp"

namespace msk::security {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

const std::string kSubject = "CN=fusion,OU=c17,O=MSK,C=DE";

/// A fresh directory for one test, removed with everything in it.
using msk::test_data::TempDir;

using msk::test_data::read_text_file;
using msk::test_data::write_text_file;

unsigned mode_of(const fs::path& file) {
  struct stat st{};
  EXPECT_EQ(::stat(file.c_str(), &st), 0) << file;
  return st.st_mode & 07777;
}

int run(const std::string& command) { return std::system((command + " >/dev/null 2>&1").c_str()); }

struct Pki : ::testing::Test {
  TempDir dir;
  PrivateKey ca_key = PrivateKey::generate();
  Certificate ca = make_ca(ca_key, "CN=Identity CA,O=MSK,C=DE", valid_for(24h));
  PrivateKey key = PrivateKey::generate();
  Certificate cert = issue_certificate(ca, ca_key, key, kSubject, valid_for(24h));
};

TEST_F(Pki, KeyPemRoundTripWithMode0600) {
  const fs::path file = dir.path() / "key.pem";
  write_text_file(file, "old key");
  ASSERT_EQ(::chmod(file.c_str(), 0644), 0);
  key.write_pem(file);
  EXPECT_EQ(mode_of(file), 0600u);
  EXPECT_FALSE(fs::exists(dir.path() / "key.pem.tmp"));
  EXPECT_NE(read_text_file(file).find("-----BEGIN PRIVATE KEY-----"), std::string::npos);  // PKCS#8, unencrypted
  const PrivateKey read = PrivateKey::read_pem(file);
  EXPECT_TRUE(cert.matches(read));
  EXPECT_EQ(EVP_PKEY_eq(read.get(), key.get()), 1);
}

TEST_F(Pki, CertificatePemRoundTripWithMode0644) {
  const fs::path file = dir.path() / "cert.pem";
  cert.write_pem(file);
  EXPECT_EQ(mode_of(file), 0644u);
  const Certificate read = Certificate::read_pem(file);
  EXPECT_EQ(read.subject(), kSubject);
  EXPECT_EQ(read.serial(), cert.serial());
  EXPECT_EQ(read.validity(), cert.validity());
  EXPECT_EQ(X509_cmp(read.get(), cert.get()), 0);
  ca.write_pem(dir.path() / "ca.pem");
  EXPECT_EQ(run("/usr/bin/openssl verify -CAfile " + (dir.path() / "ca.pem").string() + " " + file.string()), 0);
}

TEST_F(Pki, ReadErrorsNameTheFile) {
  const fs::path missing = dir.path() / "missing.pem";
  const fs::path garbage = dir.path() / "garbage.pem";
  write_text_file(garbage, "not pem\n");
  for (const fs::path& file : {missing, garbage}) {
    try {
      (void)Certificate::read_pem(file);
      ADD_FAILURE() << "no error for " << file;
    } catch (const SecurityError& e) {
      EXPECT_EQ(e.file(), file);
      EXPECT_EQ(std::string(e.what()).rfind(file.string() + ": ", 0), 0u) << e.what();
    }
    EXPECT_THROW((void)PrivateKey::read_pem(file), SecurityError);
  }
}

TEST_F(Pki, IssuedByChecksNameAndSignature) {
  const PrivateKey other_key = PrivateKey::generate();
  const Certificate other = make_ca(other_key, "CN=Other CA,O=MSK,C=DE", valid_for(24h));
  const Certificate same_name = make_ca(other_key, ca.subject(), valid_for(24h));  // same name, other key
  EXPECT_TRUE(cert.issued_by(ca));
  EXPECT_TRUE(ca.issued_by(ca));
  EXPECT_FALSE(cert.issued_by(other));
  EXPECT_FALSE(cert.issued_by(same_name));
  EXPECT_FALSE(ca.issued_by(cert));
  EXPECT_THROW(issue_certificate(ca, other_key, key, kSubject, valid_for(1h)), std::invalid_argument);
}

TEST_F(Pki, Matches) {
  EXPECT_TRUE(cert.matches(key));
  EXPECT_FALSE(cert.matches(ca_key));
  EXPECT_FALSE(cert.matches(PrivateKey::generate()));
}

TEST_F(Pki, Extensions) {
  EXPECT_EQ(X509_check_ca(ca.get()), 1);
  EXPECT_EQ(X509_check_ca(cert.get()), 0);
  EXPECT_TRUE(X509_get_key_usage(ca.get()) & KU_KEY_CERT_SIGN);
  EXPECT_TRUE(X509_get_key_usage(cert.get()) & KU_DIGITAL_SIGNATURE);
  EXPECT_EQ(X509_get_version(cert.get()), X509_VERSION_3);
}

TEST_F(Pki, SubjectRoundTripAndDerOrder) {
  EXPECT_EQ(cert.subject(), kSubject);
  const X509_NAME* name = X509_get_subject_name(cert.get());
  ASSERT_EQ(X509_NAME_entry_count(name), 4);
  EXPECT_EQ(OBJ_obj2nid(X509_NAME_ENTRY_get_object(X509_NAME_get_entry(name, 0))), NID_countryName);
  EXPECT_EQ(OBJ_obj2nid(X509_NAME_ENTRY_get_object(X509_NAME_get_entry(name, 3))), NID_commonName);
  const Certificate spaced = issue_certificate(ca, ca_key, key, " CN = fusion , OU=c17,O = MSK,C=DE ", valid_for(1h));
  EXPECT_EQ(spaced.subject(), kSubject);
}

TEST_F(Pki, MalformedSubjectsAreRejected) {
  for (const std::string bad : {"", " ", "CN", "CN=", "=x", "CN=a,", "CN=a\\,b,O=c", "XX=y", "CN=a+O=b", "C=DEU"}) {
    try {
      (void)subject_digest(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("'" + bad + "'"), std::string::npos) << e.what();
    }
  }
}

TEST_F(Pki, SubjectDigestOfStringEqualsCertificate) {
  EXPECT_EQ(subject_digest(kSubject), subject_digest(cert));
  EXPECT_EQ(subject_digest("CN = fusion, OU=c17, O=MSK, C=DE"), subject_digest(cert));
  EXPECT_EQ(subject_digest(ca.subject()), subject_digest(ca));
  EXPECT_NE(subject_digest("CN=wrapping,OU=c17,O=MSK,C=DE"), subject_digest(cert));
  EXPECT_NE(subject_digest("C=DE,O=MSK,OU=c17,CN=fusion"), subject_digest(cert));  // order matters
}

TEST_F(Pki, ValidityAndSerial) {
  const auto from = std::chrono::system_clock::now() - 1h;
  const Validity v = valid_for(48h, from);
  EXPECT_EQ(v.not_after - v.not_before, 48h);
  EXPECT_LE(from - v.not_before, 1s);
  const Certificate a = issue_certificate(ca, ca_key, key, kSubject, v);
  const Certificate b = issue_certificate(ca, ca_key, key, kSubject, v);
  EXPECT_EQ(a.validity(), v);
  EXPECT_NE(a.serial(), b.serial());
  EXPECT_GT(a.serial(), 0u);
  EXPECT_LT(a.serial(), 1ULL << 63);
  const Certificate copy = a;  // shares the X509
  EXPECT_EQ(copy.get(), a.get());
  EXPECT_THROW(make_ca(ca_key, "CN=x", Validity{v.not_after, v.not_before}), std::invalid_argument);
}

const std::string kDocument =
    "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<dds>\n  <permissions>\n    <grant name=\"a\"/>\n"
    "  </permissions>\n</dds>\n";

TEST_F(Pki, SignThenVerifyGivesTheDocumentBack) {
  const std::string smime = sign_smime(kDocument, ca, ca_key);
  EXPECT_NE(smime.find("multipart/signed"), std::string::npos);
  EXPECT_NE(smime.find("sha-256"), std::string::npos);
  EXPECT_EQ(verify_smime(smime, ca, "doc.p7s"), kDocument);
  EXPECT_EQ(verify_smime(sign_smime("no newline at end", ca, ca_key), ca, "x"), "no newline at end");
  // A document signed by a certificate the CA issued verifies against the CA too.
  EXPECT_EQ(verify_smime(sign_smime(kDocument, cert, key), ca, "doc.p7s"), kDocument);
}

TEST_F(Pki, TamperedOrOtherCaFailsToVerify) {
  std::string smime = sign_smime(kDocument, ca, ca_key);
  const PrivateKey other_key = PrivateKey::generate();
  const Certificate other = make_ca(other_key, "CN=Other CA,O=MSK,C=DE", valid_for(24h));
  try {
    (void)verify_smime(smime, other, "permissions.p7s");
    ADD_FAILURE() << "verified against another CA";
  } catch (const SecurityError& e) {
    EXPECT_EQ(e.file(), "permissions.p7s");
    EXPECT_NE(std::string(e.what()).find("signature does not verify against the permissions CA CN=Other CA"),
              std::string::npos)
        << e.what();
  }
  smime.replace(smime.find("grant name=\"a\""), 14, "grant name=\"b\"");
  EXPECT_THROW((void)verify_smime(smime, ca, "x"), SecurityError);
  try {
    (void)verify_smime(kDocument, ca, "plain.xml");
    ADD_FAILURE() << "verified a plain document";
  } catch (const SecurityError& e) {
    EXPECT_NE(std::string(e.what()).find("not an S/MIME document"), std::string::npos) << e.what();
  }
  EXPECT_THROW(sign_smime(kDocument, ca, key), std::invalid_argument);
}

TEST_F(Pki, OpensslCommandLineAgrees) {
  const fs::path ca_pem = dir.path() / "ca.pem", ca_key_pem = dir.path() / "ca_key.pem";
  const fs::path signed_p7s = dir.path() / "signed.p7s", out = dir.path() / "out.txt";
  const fs::path doc = dir.path() / "doc.xml", cli_p7s = dir.path() / "cli.p7s";
  ca.write_pem(ca_pem);
  ca_key.write_pem(ca_key_pem);
  write_text_file(signed_p7s, sign_smime(kDocument, ca, ca_key));
  ASSERT_EQ(run("/usr/bin/openssl smime -verify -text -CAfile " + ca_pem.string() + " -in " + signed_p7s.string() +
                " -out " + out.string()),
            0);
  std::string verified = read_text_file(out);
  std::erase(verified, '\r');
  EXPECT_EQ(verified, kDocument);
  // And what the command line signs, verify_smime reads.
  write_text_file(doc, kDocument);
  ASSERT_EQ(run("/usr/bin/openssl smime -sign -text -md sha256 -signer " + ca_pem.string() + " -inkey " +
                ca_key_pem.string() + " -in " + doc.string() + " -out " + cli_p7s.string()),
            0);
  EXPECT_EQ(verify_smime(read_text_file(cli_p7s), ca, cli_p7s), kDocument);
}

}  // namespace
}  // namespace msk::security
