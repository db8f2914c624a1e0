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

/// The topics a process reads and writes: DDS topic names or fnmatch patterns ("model/*").
/// Its DDS Security permissions allow these and nothing else.
struct TopicAccess {
  std::vector<std::string> publish;
  std::vector<std::string> subscribe;
};

struct ServiceSpec;
struct Deployment;

/// What service `service` of `deployment` reads and writes, from its program (and, for msk-bag,
/// its verb: record reads whatever the deployment's services publish, play writes whatever
/// they read). Every service writes status/services, each with stream readers status/matches; failover replicas read and write
/// status/failover. \throws std::invalid_argument for a program not in programs().
TopicAccess topic_access(const Deployment& deployment, const ServiceSpec& service);

/// The supervisor's (msk-launch run): it reads status/services and status/failover and
/// writes status/launch and its own status.
TopicAccess launcher_access();

/// A monitor's (msk-launch status, wait): it reads status/* and writes nothing.
TopicAccess monitor_access();

/// An operator's (msk-bag control): it writes recorder/control and reads status/*.
TopicAccess operator_access();

/// Every program a deployment may name.
const std::vector<Program>& programs();
/// The program called `name`, or null.
const Program* find_program(const std::string& name);

}  // namespace msk::deploy
