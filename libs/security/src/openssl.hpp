#pragma once
/// \file RAII owners of OpenSSL handles and the one conversion of OpenSSL's error queue into a
/// message. Private to msk_security.
#include <openssl/bio.h>
#include <openssl/evp.h>
#include <openssl/pkcs7.h>
#include <openssl/x509.h>
#include <openssl/x509v3.h>

#include <memory>
#include <string>
#include <string_view>

namespace msk::security::detail {

template <auto Free>
struct Deleter {
  template <typename T>
  void operator()(T* p) const noexcept {
    Free(p);
  }
};

using BioPtr = std::unique_ptr<BIO, Deleter<BIO_free_all>>;
using PkeyPtr = std::unique_ptr<EVP_PKEY, Deleter<EVP_PKEY_free>>;
using X509Ptr = std::unique_ptr<X509, Deleter<X509_free>>;
using X509NamePtr = std::unique_ptr<X509_NAME, Deleter<X509_NAME_free>>;
using X509ExtPtr = std::unique_ptr<X509_EXTENSION, Deleter<X509_EXTENSION_free>>;
using X509StorePtr = std::unique_ptr<X509_STORE, Deleter<X509_STORE_free>>;
using Pkcs7Ptr = std::unique_ptr<PKCS7, Deleter<PKCS7_free>>;

/// Drains OpenSSL's (thread-local) error queue into one line, the reasons (with their detail
/// text, e.g. "Verify error: certificate has expired") joined by "; ";
/// "unknown OpenSSL error" when the queue is empty.
std::string openssl_error();

/// Empties OpenSSL's error queue, after a failure that was handled (e.g. a false issued_by).
void clear_openssl_errors() noexcept;

/// A read-only memory BIO over \p data, which must outlive it. Throws std::bad_alloc.
BioPtr memory_bio(std::string_view data);

/// An empty writable memory BIO. Throws std::bad_alloc.
BioPtr memory_bio();

/// The bytes written so far to the memory BIO \p bio.
std::string bio_contents(BIO* bio);

}  // namespace msk::security::detail
