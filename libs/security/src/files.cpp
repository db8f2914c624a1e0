#include <security/files.hpp>

namespace msk::security {

SecurityError::SecurityError(const std::filesystem::path& file, const std::string& message)
    : std::runtime_error(file.string() + ": " + message), file_(file) {}

SecurityFiles files_in(const std::filesystem::path& folder) {
  const std::filesystem::path base = std::filesystem::absolute(folder);
  return SecurityFiles{
      .identity_ca = base / "identity_ca.pem",
      .identity_certificate = base / "cert.pem",
      .private_key = base / "key.pem",
      .permissions_ca = base / "permissions_ca.pem",
      .governance = base / "governance.p7s",
      .permissions = base / "permissions.p7s",
  };
}

}  // namespace msk::security
