#pragma once
/// \file A service instance's status on status/services: its state, counters and message,
/// published on every change of state or message and at least once a period, so that a
/// supervisor (msk-launch) and monitors can tell readiness and health from the bus alone.
#include <bus/participant.hpp>
#include <bus/writer.hpp>
#include <timing/clock.hpp>
#include <wire/types.hpp>

#include <chrono>
#include <cstdint>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace msk::runtime {

/// The state a service reports (wire::ServiceState).
enum class State {
  starting,  ///< up, not yet doing its job (no model yet, decomposing, ...)
  ready,     ///< doing its job
  degraded,  ///< doing it with errors; the message says which
  stopping,  ///< on its way out
};

/// "starting", "ready", "degraded" or "stopping".
const char* to_string(State state) noexcept;
/// The wire state of `state` and back.
wire::ServiceState to_wire(State state) noexcept;
State from_wire(wire::ServiceState state) noexcept;

/// One figure of the newest frame a node put out (wire::StatusFigure).
struct StatusFigure {
  std::string name;  ///< e.g. marker_error_rms
  double value = 0;
  std::string unit;  ///< e.g. m
};

/// What a node says about itself.
struct StatusReport {
  State state = State::starting;
  uint32_t model_revision = 0;
  uint64_t frames_in = 0, frames_out = 0, frames_dropped = 0, bad_samples = 0;
  double mean_latency_s = 0;  ///< source stamp to output written (s)
  std::string message;
  uint64_t frames_missed = 0;  ///< input frame indices never received (runtime::FrameGaps)
  uint64_t last_frame = 0;     ///< newest frame index put out
  std::string role;            ///< failover replicas: primary, standby or taking over; else empty
  /// Figures of frame last_frame; a change of them alone publishes nothing before the period.
  std::vector<StatusFigure> figures;
};

/// The instance name a service reports: $MSK_SERVICE_NAME when set (a supervisor names each
/// instance of a deployment so), else `program_service`.
std::string instance_name(const std::string& program_service);

/// The monotonic clock the runtime paces itself with (status, failover leases, frame gates).
using Clock = timing::Clock;

/// Publishes one service instance's StatusReport on status/services. Thread-safe. Under
/// systemd (a unit of Type=notify) it also tells systemd when the service is first ready and
/// when it stops.
class StatusPublisher {
 public:
  /// Creates the status writer. `service` is the program's service name ("fusion"); the
  /// instance name published is instance_name(service), the host bus::host_name().
  /// \throws bus::BusError when the writer cannot be created.
  StatusPublisher(const bus::Participant& participant, const std::string& service,
                  std::chrono::milliseconds period = std::chrono::seconds(1), Clock clock = {});

  /// Publishes `report` when its state or message differs from the last one published or
  /// the period has passed since; returns whether it did. A degraded state is held for a
  /// period after it was last published (a report of another state waits), so that a
  /// monitor that keeps only the newest sample sees it. After stop(), the state published
  /// is always stopping.
  bool update(const StatusReport& report);
  /// Publishes `report` now.
  void publish(const StatusReport& report);
  /// Publishes the newest report given (to update or publish) with state stopping: its
  /// counters and figures are the final ones. Later updates keep that state.
  void stop();

  /// The instance name and host this publisher reports as.
  const std::string& service() const noexcept { return service_; }
  const std::string& host() const noexcept { return host_; }
  /// The last report published, if any.
  std::optional<StatusReport> last() const;

 private:
  void write_locked(StatusReport report);

  std::string service_, host_;
  std::chrono::milliseconds period_;
  Clock clock_;
  bus::Writer<wire::ServiceStatus> writer_;
  mutable std::mutex mutex_;
  std::optional<StatusReport> last_;    // published
  std::optional<StatusReport> newest_;  // given, published or not
  std::chrono::steady_clock::time_point last_time_{}, degraded_time_{};
  bool stopped_ = false;
  bool notified_ready_ = false;
};

}  // namespace msk::runtime
