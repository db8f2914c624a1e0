// S/MIME signing and verification of governance and permissions documents (see smime.hpp).
#include <security/files.hpp>
#include <security/smime.hpp>

#include "openssl.hpp"
#include "subject.hpp"

#include <openssl/pem.h>

#include <new>
#include <stdexcept>

namespace msk::security {

using namespace detail;

namespace {

std::string crlf_to_lf(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i)
    if (!(text[i] == '\r' && i + 1 < text.size() && text[i + 1] == '\n')) out += text[i];
  return out;
}

/// A store trusting only \p ca, verifying at time \p at.
X509StorePtr store_of(const Certificate& ca, std::chrono::system_clock::time_point at) {
  X509StorePtr store(X509_STORE_new());
  if (!store) throw std::bad_alloc();
  if (X509_STORE_add_cert(store.get(), ca.get()) != 1)
    throw SecurityError("", "cannot trust CA " + ca.subject() + ": " + openssl_error());
  X509_VERIFY_PARAM_set_time(X509_STORE_get0_param(store.get()),
                             std::chrono::system_clock::to_time_t(std::chrono::floor<std::chrono::seconds>(at)));
  return store;
}

/// The subjects of the certificates that signed \p p7, for the message when it does not verify.
std::string signer_names(PKCS7* p7) {
  STACK_OF(X509)* signers = PKCS7_get0_signers(p7, nullptr, 0);
  std::string names;
  for (int i = 0; i < sk_X509_num(signers); ++i)
    names += (names.empty() ? "'" : ", '") + name_string(X509_get_subject_name(sk_X509_value(signers, i))) + "'";
  sk_X509_free(signers);
  clear_openssl_errors();
  return names.empty() ? "an unknown certificate" : names;
}

}  // namespace

std::string sign_smime(const std::string& document, const Certificate& signer, const PrivateKey& key) {
  if (!signer.matches(key))
    throw std::invalid_argument("the signing key is not the key of certificate '" + signer.subject() + "'");
  constexpr int flags = PKCS7_DETACHED | PKCS7_TEXT | PKCS7_STREAM | PKCS7_PARTIAL;
  BioPtr content = memory_bio(document);
  Pkcs7Ptr p7(PKCS7_sign(nullptr, nullptr, nullptr, content.get(), flags));
  if (!p7) throw SecurityError("", "cannot start the S/MIME signature: " + openssl_error());
  if (PKCS7_sign_add_signer(p7.get(), signer.get(), key.get(), EVP_sha256(), flags) == nullptr)
    throw SecurityError("", "cannot add signer " + signer.subject() + ": " + openssl_error());
  BioPtr out = memory_bio();
  if (SMIME_write_PKCS7(out.get(), p7.get(), content.get(), flags) != 1)
    throw SecurityError("", "cannot write the S/MIME document: " + openssl_error());
  return bio_contents(out.get());
}

std::string verify_smime(const std::string& smime, const Certificate& ca, const std::filesystem::path& file,
                         std::chrono::system_clock::time_point at) {
  BioPtr in = memory_bio(smime);
  BIO* detached = nullptr;
  Pkcs7Ptr p7(SMIME_read_PKCS7(in.get(), &detached));
  BioPtr content(detached);
  if (!p7) throw SecurityError(file, "not an S/MIME document: " + openssl_error());
  if (!PKCS7_type_is_signed(p7.get())) throw SecurityError(file, "not an S/MIME document: not signed");
  const X509StorePtr store = store_of(ca, at);
  BioPtr out = memory_bio();
  if (PKCS7_verify(p7.get(), nullptr, store.get(), content.get(), out.get(), PKCS7_TEXT) != 1) {
    const std::string reason = openssl_error();
    throw SecurityError(file, "signature does not verify against the permissions CA " + ca.subject() + ": " + reason +
                                  " (signed by " + signer_names(p7.get()) + ")");
  }
  return crlf_to_lf(bio_contents(out.get()));
}

}  // namespace msk::security
