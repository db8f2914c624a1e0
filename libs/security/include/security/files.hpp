#pragma once
/// \file The six files a secured DDS participant is given (DDS Security 1.1, builtin plugins),
/// and the one folder layout msk-security writes them in.
#include <filesystem>
#include <stdexcept>
#include <string>

namespace msk::security {

/// Security material that is missing, malformed, expired or inconsistent. what() names the
/// file first: "FILE: message".
class SecurityError : public std::runtime_error {
 public:
  SecurityError(const std::filesystem::path& file, const std::string& message);
  const std::filesystem::path& file() const noexcept { return file_; }

 private:
  std::filesystem::path file_;
};

/// The files of one participant identity. All absolute once resolved by files_in().
struct SecurityFiles {
  std::filesystem::path identity_ca;           ///< PEM certificate of the identity CA
  std::filesystem::path identity_certificate;  ///< PEM certificate of this identity, issued by it
  std::filesystem::path private_key;           ///< PEM private key of this identity (mode 0600)
  std::filesystem::path permissions_ca;        ///< PEM certificate of the permissions CA
  std::filesystem::path governance;            ///< S/MIME-signed governance document
  std::filesystem::path permissions;           ///< S/MIME-signed permissions of this identity

  /// True when any file is named: the participant is to be secured.
  bool enabled() const noexcept { return !identity_certificate.empty(); }
};

/// The files of an identity folder as msk-security writes it: identity_ca.pem, cert.pem,
/// key.pem, permissions_ca.pem, governance.p7s, permissions.p7s, made absolute. Does not
/// check that they exist (check_security_files does).
SecurityFiles files_in(const std::filesystem::path& folder);

}  // namespace msk::security
