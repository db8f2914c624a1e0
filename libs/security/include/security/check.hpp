#pragma once
/// \file The checks a participant's security files must pass before a DDS vendor is given
/// them, so a lab admin gets "cert.pem: expired on ..." instead of a failed handshake.
#include <security/files.hpp>
#include <security/pki.hpp>

#include <chrono>
#include <filesystem>
#include <string>

namespace msk::security {

/// Checks \p files as DDS Security's builtin plugins would use them at time \p now, in this
/// order, and throws SecurityError naming the first offending file:
///  1. every file exists and is readable ("identity certificate not found");
///  2. the identity CA and the permissions CA are PEM certificates valid at now;
///  3. the identity certificate is one, issued by the identity CA, valid at now ("expired on
///     2026-01-02 10:00:00 UTC", "not valid before ...");
///  4. the private key parses and belongs to the identity certificate;
///  5. the private key file is not accessible by group or others ("... (mode 0644); chmod 600");
///  6. the governance document is signed by (a certificate of) the permissions CA, and is XML;
///  7. so is the permissions document;
///  8. the permissions have a grant whose subject_name equals the certificate's subject (the
///     same RDN types and values in the same order, spaces around '=' and ',' ignored), and
///     its <validity> (ISO 8601 UTC, optional trailing 'Z') contains now.
void check_security_files(const SecurityFiles& files,
                          std::chrono::system_clock::time_point now = std::chrono::system_clock::now());

/// The document signed in the S/MIME file \p file, its signature verified against \p ca at
/// time \p at (verify_smime). Throws SecurityError(file, ...) when the file cannot be read, is
/// not S/MIME or does not verify.
std::string read_signed_document(const std::filesystem::path& file, const Certificate& ca,
                                 std::chrono::system_clock::time_point at = std::chrono::system_clock::now());

}  // namespace msk::security
