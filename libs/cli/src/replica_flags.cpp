#include <cli/replica_flags.hpp>

namespace msk::cli {

void ReplicaFlags::add_to(CLI::App& app) {
  app.add_option("--failover-group", group,
                 "hot standby: the group this replica and its standbys share (default: MSK_FAILOVER_GROUP); "
                 "the ownership strength and lease are --ownership-strength and --stream-lease-ms");
}

runtime::ReplicaOptions ReplicaFlags::options() const {
  auto o = runtime::ReplicaOptions::from_environment();
  if (!group.empty()) o.failover.group = group;
  return o;
}

}  // namespace msk::cli
