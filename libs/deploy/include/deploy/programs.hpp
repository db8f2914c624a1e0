#pragma once
/// \file The programs a deployment may run: the product's services and tools that stay on
/// the bus, with what the launcher needs to know of each.
#include <string>
#include <vector>

namespace msk::deploy {

/// A program a deployment may name.
struct Program {
  std::string name;         ///< "msk-fusion"
  std::string service;      ///< the service name it reports on status/services by default
  bool takes_port = false;  ///< listens on TCP; a service's `port` becomes --port N
  std::string summary;
  bool per_muscle = false;  ///< takes a share of the muscles (--shard I/N, --muscles): may be sharded
  bool failover = false;    ///< may have hot standbys (--failover-group and the stream settings)
};

/// Every program a deployment may name.
const std::vector<Program>& programs();
/// The program called `name`, or null.
const Program* find_program(const std::string& name);

}  // namespace msk::deploy
