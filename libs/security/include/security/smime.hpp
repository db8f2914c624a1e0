#pragma once
/// \file S/MIME signing and verification of DDS Security governance and permissions documents
/// (what `openssl smime -sign -text` writes and DDS Security's builtin access control reads).
#include <security/pki.hpp>

#include <chrono>
#include <filesystem>
#include <string>

namespace msk::security {

/// \p document signed by \p signer with \p key, as `openssl smime -sign -text -signer cert
/// -inkey key` writes it: S/MIME multipart/signed, the signature detached (PKCS#7, SHA-256,
/// the signer certificate included), a "Content-Type: text/plain" header prepended to the
/// signed content, lines ending in CRLF. Preconditions: key is signer's private key; signer
/// allows digitalSignature (make_ca's CAs do). Throws std::invalid_argument when key does not
/// match signer, SecurityError (file "") when OpenSSL fails.
std::string sign_smime(const std::string& document, const Certificate& signer, const PrivateKey& key);

/// The document signed in \p smime (an S/MIME text as sign_smime writes it), after verifying
/// that the signature is valid and its signer certificate chains to \p ca (or is \p ca) at time
/// \p at. The text/plain header is removed and CRLF line ends are turned back into LF, so
/// sign_smime then verify_smime gives back an LF document byte for byte. \p file only names
/// the document in errors. Throws SecurityError(file, "not an S/MIME document: ...") or
/// SecurityError(file, "signature does not verify against the permissions CA <subject>:
/// <OpenSSL's reason> (signed by '<signer subject>')").
std::string verify_smime(const std::string& smime, const Certificate& ca, const std::filesystem::path& file,
                         std::chrono::system_clock::time_point at = std::chrono::system_clock::now());

}  // namespace msk::security
