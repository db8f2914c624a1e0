#pragma once
/// \file The PKI of DDS Security's builtin authentication (PKI-DH): ECDSA P-256 keys, X.509 v3
/// CA and identity certificates, subject names and the subject digest a participant's GUID and
/// handshake role derive from.
#include <array>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <string>

// OpenSSL's handle types, so this header does not pull in OpenSSL's.
struct evp_pkey_st;
struct x509_st;

namespace msk::security {

/// An ECDSA private key (OpenSSL EVP_PKEY), owned; move-only.
class PrivateKey {
 public:
  /// A new ECDSA key on NIST P-256 (prime256v1), from OpenSSL's CSPRNG. Throws SecurityError
  /// (file "") when OpenSSL fails.
  static PrivateKey generate();

  /// The key in the PEM file \p file (PKCS#8 or traditional, unencrypted). Throws
  /// SecurityError(file, ...) when it cannot be read or holds no (unencrypted) private key.
  static PrivateKey read_pem(const std::filesystem::path& file);

  /// Writes the key to \p file as unencrypted PKCS#8 PEM, with mode 0600 from its creation: it
  /// is written to "<file>.tmp" and renamed over \p file, so replacing a key never leaves a
  /// half-written or world-readable one. Throws SecurityError(file or its .tmp, ...).
  void write_pem(const std::filesystem::path& file) const;

  /// The OpenSSL key, owned by this object; never null unless moved from.
  evp_pkey_st* get() const noexcept { return key_; }

  PrivateKey(PrivateKey&& other) noexcept;
  PrivateKey& operator=(PrivateKey&& other) noexcept;
  PrivateKey(const PrivateKey&) = delete;
  PrivateKey& operator=(const PrivateKey&) = delete;
  ~PrivateKey();

  /// Takes ownership of \p key (non-null).
  explicit PrivateKey(evp_pkey_st* key) noexcept : key_(key) {}

 private:
  evp_pkey_st* key_;
};

/// The time interval a certificate or permissions grant is valid in, both ends included
/// (X.509 resolution: whole seconds).
struct Validity {
  std::chrono::system_clock::time_point not_before;
  std::chrono::system_clock::time_point not_after;
  /// True when \p t lies in [not_before, not_after].
  bool contains(std::chrono::system_clock::time_point t) const noexcept { return not_before <= t && t <= not_after; }
  bool operator==(const Validity&) const = default;
};

/// [from, from + duration], from truncated to whole seconds. Precondition: duration > 0.
Validity valid_for(std::chrono::hours duration,
                   std::chrono::system_clock::time_point from = std::chrono::system_clock::now());

/// An X.509 certificate (OpenSSL X509). Copies share the immutable certificate (X509_up_ref).
class Certificate {
 public:
  /// The first certificate in the PEM file \p file. Throws SecurityError(file, ...) when it
  /// cannot be read or holds no PEM certificate.
  static Certificate read_pem(const std::filesystem::path& file);

  /// Writes the certificate to \p file as PEM, mode 0644, atomically (through "<file>.tmp").
  /// Throws SecurityError(file or its .tmp, ...).
  void write_pem(const std::filesystem::path& file) const;

  /// The subject as DDS permissions documents write it: RFC 4514, RDNs comma-separated, most
  /// specific first, e.g. "CN=fusion,OU=c17,O=MSK,C=DE".
  std::string subject() const;

  /// notBefore and notAfter.
  Validity validity() const;

  /// The serial number. Throws SecurityError (file "") when it does not fit 64 bits or is
  /// negative (never for certificates made here).
  std::uint64_t serial() const;

  /// True when this certificate's issuer name is \p ca's subject and its signature verifies
  /// with \p ca's public key. Does not look at validity times or extensions.
  bool issued_by(const Certificate& ca) const;

  /// True when \p key is the private half of this certificate's public key.
  bool matches(const PrivateKey& key) const;

  /// The OpenSSL certificate, owned by this object; never null unless moved from.
  x509_st* get() const noexcept { return cert_; }

  Certificate(const Certificate& other) noexcept;
  Certificate& operator=(const Certificate& other) noexcept;
  Certificate(Certificate&& other) noexcept;
  Certificate& operator=(Certificate&& other) noexcept;
  ~Certificate();

  /// Takes ownership of \p cert (non-null).
  explicit Certificate(x509_st* cert) noexcept : cert_(cert) {}

 private:
  x509_st* cert_;
};

/// A self-signed X.509 v3 CA certificate for \p key: subject = issuer = \p subject (RFC 4514
/// string as Certificate::subject() returns), basicConstraints critical CA:TRUE, keyUsage
/// critical keyCertSign, cRLSign, digitalSignature (so the CA may sign governance and
/// permissions documents itself), subjectKeyIdentifier, SHA-256, random positive 63-bit
/// serial. Throws std::invalid_argument for a malformed subject or an empty validity,
/// SecurityError (file "") when OpenSSL fails.
Certificate make_ca(const PrivateKey& key, const std::string& subject, const Validity& validity);

/// An end-entity X.509 v3 identity certificate for \p subject_key, issued and signed by \p ca
/// with \p ca_key: basicConstraints critical CA:FALSE, keyUsage critical digitalSignature (what
/// PKI-DH's ECDSA handshake signatures need), subject and authority key identifiers, SHA-256,
/// random positive 63-bit serial (so a rotated certificate differs). Precondition: ca_key is
/// \p ca's key. Throws std::invalid_argument for a malformed subject, an empty validity or a
/// ca_key that does not match ca; SecurityError (file "") when OpenSSL fails.
Certificate issue_certificate(const Certificate& ca, const PrivateKey& ca_key, const PrivateKey& subject_key,
                              const std::string& subject, const Validity& validity);

/// SHA-256 of the DER encoding (i2d_X509_NAME) of the X.509 name \p subject denotes
/// ("CN=fusion,OU=c17,O=MSK,C=DE", most specific first; DER order C, O, OU, CN). DDS Security
/// derives the participant GUID from it, and the lower digest starts the handshake. Throws
/// std::invalid_argument naming the string when it is malformed (escapes, quotes, '+',
/// unknown attribute types, empty parts).
std::array<std::uint8_t, 32> subject_digest(const std::string& subject);

/// SHA-256 of the DER encoding of \p certificate's subject name; equals
/// subject_digest(certificate.subject()) for certificates made by make_ca/issue_certificate.
std::array<std::uint8_t, 32> subject_digest(const Certificate& certificate);

}  // namespace msk::security
