// Making certificates: the self-signed CA and the identity certificates it issues (pki.hpp).
#include <security/files.hpp>
#include <security/pki.hpp>

#include "openssl.hpp"
#include "subject.hpp"
#include "time.hpp"

#include <openssl/bn.h>
#include <openssl/rand.h>

#include <new>
#include <stdexcept>
#include <utility>

namespace msk::security {

using namespace detail;

namespace {

[[noreturn]] void openssl_failed(const std::string& what) {
  throw SecurityError("", "cannot " + what + ": " + openssl_error());
}

void check_validity(const Validity& validity) {
  if (validity.not_after <= validity.not_before)
    throw std::invalid_argument("certificate validity is empty: not_after " + format_utc(validity.not_after) +
                                " is not after not_before " + format_utc(validity.not_before));
}

/// A random positive serial of 63 bits (the top bit cleared so it is positive and fits in a
/// uint64_t; never zero).
void set_random_serial(X509* cert) {
  std::array<unsigned char, 8> bytes{};
  std::uint64_t value = 0;
  while (value == 0) {
    if (RAND_bytes(bytes.data(), static_cast<int>(bytes.size())) != 1) openssl_failed("draw a random serial");
    value = 0;
    for (const unsigned char b : bytes) value = value << 8 | b;
    value &= 0x7fff'ffff'ffff'ffffULL;
  }
  if (ASN1_INTEGER_set_uint64(X509_get_serialNumber(cert), value) != 1) openssl_failed("set the serial");
}

void add_extension(X509* cert, X509V3_CTX* ctx, int nid, const char* value) {
  X509ExtPtr ext(X509V3_EXT_conf_nid(nullptr, ctx, nid, value));
  if (!ext || X509_add_ext(cert, ext.get(), -1) != 1) openssl_failed(std::string("add extension ") + value);
}

/// A v3 certificate for \p subject_key with the given names and validity, not yet signed.
X509Ptr new_certificate(const PrivateKey& subject_key, const X509_NAME* subject, const X509_NAME* issuer,
                        const Validity& validity) {
  check_validity(validity);
  X509Ptr cert(X509_new());
  if (!cert) throw std::bad_alloc();
  if (X509_set_version(cert.get(), X509_VERSION_3) != 1) openssl_failed("set the version");
  set_random_serial(cert.get());
  if (X509_set_subject_name(cert.get(), subject) != 1 || X509_set_issuer_name(cert.get(), issuer) != 1)
    openssl_failed("set the names");
  if (!set_asn1(X509_getm_notBefore(cert.get()), validity.not_before) ||
      !set_asn1(X509_getm_notAfter(cert.get()), validity.not_after))
    openssl_failed("set the validity");
  if (X509_set_pubkey(cert.get(), subject_key.get()) != 1) openssl_failed("set the public key");
  return cert;
}

Certificate sign(X509Ptr cert, const PrivateKey& signer) {
  if (X509_sign(cert.get(), signer.get(), EVP_sha256()) <= 0) openssl_failed("sign the certificate");
  return Certificate(cert.release());
}

}  // namespace

Certificate make_ca(const PrivateKey& key, const std::string& subject, const Validity& validity) {
  const X509NamePtr name = make_name(subject);
  X509Ptr cert = new_certificate(key, name.get(), name.get(), validity);
  X509V3_CTX ctx;
  X509V3_set_ctx(&ctx, cert.get(), cert.get(), nullptr, nullptr, 0);
  add_extension(cert.get(), &ctx, NID_basic_constraints, "critical,CA:TRUE");
  add_extension(cert.get(), &ctx, NID_key_usage, "critical,keyCertSign,cRLSign,digitalSignature");
  add_extension(cert.get(), &ctx, NID_subject_key_identifier, "hash");
  return sign(std::move(cert), key);
}

Certificate issue_certificate(const Certificate& ca, const PrivateKey& ca_key, const PrivateKey& subject_key,
                              const std::string& subject, const Validity& validity) {
  if (!ca.matches(ca_key))
    throw std::invalid_argument("the CA key given to sign '" + subject + "' is not the key of CA '" + ca.subject() +
                                "'");
  const X509NamePtr name = make_name(subject);
  X509Ptr cert = new_certificate(subject_key, name.get(), X509_get_subject_name(ca.get()), validity);
  X509V3_CTX ctx;
  X509V3_set_ctx(&ctx, ca.get(), cert.get(), nullptr, nullptr, 0);
  add_extension(cert.get(), &ctx, NID_basic_constraints, "critical,CA:FALSE");
  add_extension(cert.get(), &ctx, NID_key_usage, "critical,digitalSignature");
  add_extension(cert.get(), &ctx, NID_subject_key_identifier, "hash");
  add_extension(cert.get(), &ctx, NID_authority_key_identifier, "keyid:always");
  return sign(std::move(cert), ca_key);
}

}  // namespace msk::security
