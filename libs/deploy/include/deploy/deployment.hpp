#pragma once
/// \file A deployment of the pipeline (proto/msk/deploy.proto): hosts, the DDS domain and
/// partition, and per service the program, arguments, vendor, host, start dependencies and
/// restart policy. Read from protobuf text format and validated as a whole; every error
/// names the file and line.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace msk::deploy {

/// A deployment file that cannot be read or is not valid. what() is "FILE:LINE: message"
/// (line 0 when the fault is not on one line, e.g. a file that cannot be opened).
class DeploymentError : public std::runtime_error {
 public:
  DeploymentError(const std::string& file, int line, const std::string& message);
  const std::string& file() const noexcept { return file_; }
  int line() const noexcept { return line_; }
  /// The message without the file and line.
  const std::string& message() const noexcept { return message_; }

 private:
  std::string file_;
  int line_;
  std::string message_;
};

/// A machine of the deployment.
struct HostSpec {
  std::string name;
  std::string address;  ///< empty: this machine
  std::string netns;    ///< network namespace standing for the host (tests); empty: none
  int line = 0;         ///< where the host is declared
};

/// What is done when a service's process exits.
struct RestartPolicy {
  enum class Kind { never, on_failure, always };
  Kind kind = Kind::never;
  uint32_t max_restarts = 0;  ///< 0: no limit
  double backoff_s = 0.5;     ///< delay before the first restart
  double max_backoff_s = 30;  ///< each further delay doubles, up to this
  /// The delay before restart number `restart` (1 for the first), in seconds.
  double delay_s(uint32_t restart) const noexcept;
};

/// "never", "on-failure" or "always".
const char* to_string(RestartPolicy::Kind kind) noexcept;

/// One service instance.
struct ServiceSpec {
  std::string name;                ///< unique; the instance name on status/services
  std::string program;             ///< one of programs()
  std::vector<std::string> args;   ///< with ${deploy} and ${data} expanded, and --port added
  std::string host;                ///< a HostSpec's name
  std::string vendor;              ///< "cyclone" or "fastdds"
  std::filesystem::path config;    ///< absolute vendor config file; empty: the vendor's defaults
  std::vector<std::string> after;  ///< services that must be ready first
  RestartPolicy restart;
  std::vector<std::string> env;  ///< NAME=value
  uint32_t port = 0;             ///< TCP port it listens on (0: none)
  bool finite = false;           ///< ends by itself; exit 0 is done
  double ready_timeout_s = 120;
  int line = 0;  ///< where the service is declared
};

/// A validated deployment.
struct Deployment {
  std::string name;
  uint32_t domain = 0;
  std::string partition;
  std::vector<HostSpec> hosts;
  std::vector<ServiceSpec> services;  ///< in start order: every service after those it waits for
  /// Some service has hot standbys: every frame stream goes with exclusive ownership.
  bool exclusive_streams = false;
  /// Frame streams live or lossless (bus { stream_mode }); empty: the programs' default (live).
  std::string stream_mode;
  std::filesystem::path file;  ///< the file it was read from (absolute)
  /// The security folder (security { dir }), absolute as on the hosts that run it; empty:
  /// the bus runs unsecured. Service NAME's identity is security_dir/NAME.
  std::filesystem::path security_dir;

  /// The service or host called `name`, or null.
  const ServiceSpec* find_service(const std::string& name) const;
  const HostSpec* find_host(const std::string& name) const;
  /// The services of host `name`, in start order.
  std::vector<const ServiceSpec*> services_on(const std::string& host) const;
};

/// How ${...} in arguments expand.
struct ReadOptions {
  /// ${data}: the data root. Empty: $MSK_DATA_ROOT, else ${deploy}/../../shared/data.
  std::filesystem::path data_root;
  /// Check that vendor config files exist (off to validate a file for another machine).
  bool check_files = true;
  /// Where the deployment's folder is on the hosts that run it (${deploy}, and the base of
  /// relative config paths); empty: the file's own folder. For exports to another prefix.
  std::filesystem::path deploy_dir_as;
};

/// The environment a service's process gets, before its own `env`: the bus settings
/// (MSK_DDS_VENDOR, MSK_DDS_DOMAIN, MSK_DDS_CONFIG, MSK_DDS_PARTITION, MSK_STREAM_MODE when the
/// deployment sets one, and MSK_STREAM_OWNERSHIP=exclusive in a deployment with standbys) and its instance and host
/// names (MSK_SERVICE_NAME, MSK_HOST_NAME), MSK_DDS_SECURITY=security_dir/NAME in a secured
/// deployment, then `service.env` (where a replicated service's
/// failover settings are: MSK_FAILOVER_GROUP, MSK_OWNERSHIP_STRENGTH, MSK_STREAM_LEASE_MS);
/// "NAME=value" each.
std::vector<std::string> service_environment(const Deployment& deployment, const ServiceSpec& service);

/// Reads and validates the deployment file at `path`.
/// \throws DeploymentError naming the file and line of the first fault: unreadable file,
///   syntax, unknown field, unknown program, host, vendor or dependency, a duplicate name, a
///   cycle in the dependencies, two services on one port of a host, a missing config file,
///   a malformed environment entry, a domain out of range.
Deployment read_deployment(const std::filesystem::path& path, const ReadOptions& options = {});

/// Parses and validates deployment `text`; `file` names it in errors and its folder is
/// ${deploy} and the base of relative config paths. \throws DeploymentError as above.
Deployment parse_deployment(const std::string& text, const std::filesystem::path& file,
                            const ReadOptions& options = {});

}  // namespace msk::deploy
