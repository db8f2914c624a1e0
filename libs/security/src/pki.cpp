// Keys, certificates and subject digests (see pki.hpp). Making certificates is in issue.cpp.
#include <security/files.hpp>
#include <security/pki.hpp>

#include "file_io.hpp"
#include "openssl.hpp"
#include "subject.hpp"
#include "time.hpp"

#include <openssl/ec.h>
#include <openssl/pem.h>
#include <openssl/sha.h>

#include <new>
#include <utility>

namespace msk::security {

using namespace detail;

namespace {

/// PEM passphrase callback that refuses: an encrypted key fails instead of prompting.
int no_passphrase(char*, int, int, void*) { return -1; }

std::array<std::uint8_t, 32> digest_of(const X509_NAME* name) {
  unsigned char* der = nullptr;
  const int length = i2d_X509_NAME(name, &der);
  if (length < 0) throw SecurityError("", "cannot DER-encode subject name: " + openssl_error());
  std::array<std::uint8_t, 32> digest{};
  SHA256(der, static_cast<std::size_t>(length), digest.data());
  OPENSSL_free(der);
  return digest;
}

}  // namespace

// --- PrivateKey ---------------------------------------------------------------------------

PrivateKey PrivateKey::generate() {
  EVP_PKEY* key = EVP_EC_gen(SN_X9_62_prime256v1);
  if (key == nullptr) throw SecurityError("", "cannot generate an ECDSA P-256 key: " + openssl_error());
  return PrivateKey(key);
}

PrivateKey PrivateKey::read_pem(const std::filesystem::path& file) {
  const std::string pem = read_file(file);
  BioPtr bio = memory_bio(pem);
  EVP_PKEY* key = PEM_read_bio_PrivateKey(bio.get(), nullptr, no_passphrase, nullptr);
  if (key == nullptr) throw SecurityError(file, "not an unencrypted PEM private key: " + openssl_error());
  return PrivateKey(key);
}

void PrivateKey::write_pem(const std::filesystem::path& file) const {
  BioPtr bio = memory_bio();
  if (PEM_write_bio_PKCS8PrivateKey(bio.get(), key_, nullptr, nullptr, 0, nullptr, nullptr) != 1)
    throw SecurityError(file, "cannot encode the private key: " + openssl_error());
  write_file_atomically(file, bio_contents(bio.get()), 0600);
}

PrivateKey::PrivateKey(PrivateKey&& other) noexcept : key_(std::exchange(other.key_, nullptr)) {}

PrivateKey& PrivateKey::operator=(PrivateKey&& other) noexcept {
  if (this != &other) {
    EVP_PKEY_free(key_);
    key_ = std::exchange(other.key_, nullptr);
  }
  return *this;
}

PrivateKey::~PrivateKey() { EVP_PKEY_free(key_); }

// --- Validity -----------------------------------------------------------------------------

Validity valid_for(std::chrono::hours duration, std::chrono::system_clock::time_point from) {
  const auto start = std::chrono::floor<std::chrono::seconds>(from);
  return Validity{start, start + duration};
}

// --- Certificate --------------------------------------------------------------------------

Certificate Certificate::read_pem(const std::filesystem::path& file) {
  const std::string pem = read_file(file);
  BioPtr bio = memory_bio(pem);
  X509* cert = PEM_read_bio_X509(bio.get(), nullptr, no_passphrase, nullptr);
  if (cert == nullptr) throw SecurityError(file, "not a PEM certificate: " + openssl_error());
  return Certificate(cert);
}

void Certificate::write_pem(const std::filesystem::path& file) const {
  BioPtr bio = memory_bio();
  if (PEM_write_bio_X509(bio.get(), cert_) != 1)
    throw SecurityError(file, "cannot encode the certificate: " + openssl_error());
  write_file_atomically(file, bio_contents(bio.get()), 0644);
}

std::string Certificate::subject() const { return name_string(X509_get_subject_name(cert_)); }

Validity Certificate::validity() const {
  const auto not_before = from_asn1(X509_get0_notBefore(cert_));
  const auto not_after = from_asn1(X509_get0_notAfter(cert_));
  // A certificate with unreadable times is never valid.
  if (!not_before || !not_after) return Validity{std::chrono::system_clock::time_point::max(), {}};
  return Validity{*not_before, *not_after};
}

std::uint64_t Certificate::serial() const {
  std::uint64_t value = 0;
  if (ASN1_INTEGER_get_uint64(&value, X509_get0_serialNumber(cert_)) != 1)
    throw SecurityError("", "certificate serial number is negative or longer than 64 bits: " + openssl_error());
  return value;
}

bool Certificate::issued_by(const Certificate& ca) const {
  if (X509_NAME_cmp(X509_get_issuer_name(cert_), X509_get_subject_name(ca.cert_)) != 0) return false;
  EVP_PKEY* ca_key = X509_get0_pubkey(ca.cert_);
  const bool verified = ca_key != nullptr && X509_verify(cert_, ca_key) == 1;
  clear_openssl_errors();
  return verified;
}

bool Certificate::matches(const PrivateKey& key) const {
  const EVP_PKEY* public_key = X509_get0_pubkey(cert_);
  const bool same = public_key != nullptr && key.get() != nullptr && EVP_PKEY_eq(public_key, key.get()) == 1;
  clear_openssl_errors();
  return same;
}

Certificate::Certificate(const Certificate& other) noexcept : cert_(other.cert_) {
  if (cert_ != nullptr) X509_up_ref(cert_);
}

Certificate& Certificate::operator=(const Certificate& other) noexcept {
  if (this != &other) {
    if (other.cert_ != nullptr) X509_up_ref(other.cert_);
    X509_free(cert_);
    cert_ = other.cert_;
  }
  return *this;
}

Certificate::Certificate(Certificate&& other) noexcept : cert_(std::exchange(other.cert_, nullptr)) {}

Certificate& Certificate::operator=(Certificate&& other) noexcept {
  if (this != &other) {
    X509_free(cert_);
    cert_ = std::exchange(other.cert_, nullptr);
  }
  return *this;
}

Certificate::~Certificate() { X509_free(cert_); }

// --- Subject digests ----------------------------------------------------------------------

std::array<std::uint8_t, 32> subject_digest(const std::string& subject) { return digest_of(make_name(subject).get()); }

std::array<std::uint8_t, 32> subject_digest(const Certificate& certificate) {
  return digest_of(X509_get_subject_name(certificate.get()));
}

}  // namespace msk::security
