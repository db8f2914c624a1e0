// How a per-frame service (msk-fusion, msk-wrapping, msk-fibres) runs among its replicas:
// --failover-group NAME (default $MSK_FAILOVER_GROUP); the frame file's folder comes from
// $MSK_STATE_DIR (msk-launch and the systemd units set it).
#pragma once

#include <runtime/failover.hpp>

#include <CLI/CLI.hpp>

#include <string>

namespace msk::cli {

/// The value of --failover-group as given (empty: not given).
struct ReplicaFlags {
  std::string group;

  /// Adds the option to `app`, bound to this object, which must outlive the parsing.
  void add_to(CLI::App& app);
  /// The environment's replica options with the group given here, if any.
  runtime::ReplicaOptions options() const;
};

}  // namespace msk::cli
