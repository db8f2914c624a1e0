#pragma once
// The launcher on the bus: every service's own status (status/services) and every
// supervisor's view (status/launch) as they arrive, joined into table rows; and the writer of
// this supervisor's view.
#include <launch/supervisor.hpp>
#include <launch/table.hpp>

#include <bus/participant.hpp>
#include <bus/reader.hpp>
#include <bus/writer.hpp>
#include <wire/types.hpp>

#include <chrono>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace msk::launch {

/// Whether a service's own status says it is up: ready, or degraded (doing its job, with errors).
bool is_up(const wire::ServiceStatus& status) noexcept;

/// Follows status/services and status/launch.
class StatusMonitor {
 public:
  /// \throws bus errors when the readers cannot be created.
  explicit StatusMonitor(const bus::Participant& participant);

  /// Waits up to `timeout` for status samples and takes every one that arrived.
  void spin(std::chrono::milliseconds timeout);

  /// The newest own status of service `service` on host `host`, or null.
  const wire::ServiceStatus* status(const std::string& service, const std::string& host) const;
  /// Whether service `service` (on any host) says it is ready or degraded in a status that
  /// arrived within `fresh` (statuses come once a second; a dead service's stop coming).
  bool up(const std::string& service, std::chrono::milliseconds fresh = std::chrono::seconds(3)) const;
  /// Rows of every instance seen, sorted by host and service: the supervisor's view where
  /// one was published, joined with the service's own status (only one from the process the
  /// supervisor says runs, or the last one when none runs).
  std::vector<Row> rows() const;

 private:
  struct Seen {
    wire::ServiceStatus status;
    std::chrono::steady_clock::time_point at;
  };
  bus::Reader<wire::ServiceStatus> services_;
  bus::Reader<wire::SupervisedService> launch_;
  std::map<std::pair<std::string, std::string>, Seen> statuses_;  ///< by (service, host)
  std::map<std::pair<std::string, std::string>, wire::SupervisedService> supervised_;
};

/// Rows of a supervisor's services: its view joined with their own statuses in `monitor`
/// (a status counts only when it comes from the current process, or the last one; none
/// without a monitor).
std::vector<Row> supervised_rows(const Supervisor& supervisor, const StatusMonitor* monitor);

/// Publishes a supervisor's view on status/launch.
class LaunchStatusWriter {
 public:
  LaunchStatusWriter(const bus::Participant& participant, std::string deployment);
  /// Publishes every service's state (once a second and on every change; call often).
  void update(const Supervisor& supervisor);

 private:
  bus::Writer<wire::SupervisedService> writer_;
  std::string deployment_;
  std::vector<std::pair<ProcessState, int>> last_;
  std::chrono::steady_clock::time_point last_time_{};
};

}  // namespace msk::launch
