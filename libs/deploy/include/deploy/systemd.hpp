#pragma once
/// \file A deployment's services of one host as systemd units, so that a lab's hosts run the
/// same deployment under the supervisor Linux already has.
#include <deploy/deployment.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace msk::deploy {

/// One unit file.
struct UnitFile {
  std::string name;  ///< "msk-demo-fusion.service"
  std::string text;
};

/// How the units refer to the installation on the host.
struct SystemdOptions {
  std::string host;              ///< the deployment's host whose services are exported
  std::filesystem::path prefix;  ///< where the product is installed there (programs in prefix/bin)
};

/// The units of `options.host`'s services: one Type=notify service per instance (the program
/// tells systemd when it is ready), ordered after the services it waits for on the same host,
/// with the restart policy, the bus settings in its environment, and a target
/// (msk-<deployment>.target) that starts them all. Dependencies on services of other hosts
/// cannot be ordered by systemd; they are written as comments.
/// \throws DeploymentError when the host is not in the deployment.
std::vector<UnitFile> systemd_units(const Deployment& deployment, const SystemdOptions& options);

/// `arg` quoted for an ExecStart= line (spaces, quotes, backslashes, '$' and '%' escaped).
std::string systemd_quote(const std::string& arg);

}  // namespace msk::deploy
