#pragma once
/// \file The supervisor's decisions, apart from processes and the bus: which service starts
/// when (after the services it waits for are up), what an exit means under the restart
/// policy (restart after a growing delay, done, failed), and when a service that does not
/// become ready is stopped. Time comes from an injectable clock.
#include <timing/clock.hpp>

#include <deploy/deployment.hpp>

#include <chrono>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace msk::launch {

using TimePoint = timing::TimePoint;
/// The supervisor's clock; injectable for tests (timing::ManualClock).
using Clock = timing::Clock;

/// What the supervisor did with one service (wire::ProcessState, plus done).
enum class ProcessState {
  waiting,   ///< for the services it waits for
  starting,  ///< its process runs, its status does not yet say it is ready
  ready,     ///< its status says ready (or degraded: it is up)
  backoff,   ///< it exited; a restart is due after a delay
  failed,    ///< it exited and is not restarted
  done,      ///< a finite service that exited 0
  stopped,   ///< stopped by the supervisor
};

/// "waiting", "starting", "ready", "backoff", "failed", "done" or "stopped".
const char* to_string(ProcessState state) noexcept;

/// One service as the supervisor sees it.
struct Supervised {
  const deploy::ServiceSpec* spec = nullptr;
  ProcessState state = ProcessState::waiting;
  int pid = 0;             ///< of the running process; 0 when none runs
  uint32_t restarts = 0;   ///< restarts so far
  int last_exit = -1;      ///< exit code of the previous process (128 + signal); -1: none yet
  std::string message;     ///< why it is in its state
  TimePoint since{};       ///< when it entered its state
  TimePoint due{};         ///< backoff: when the restart is due
  bool timed_out = false;  ///< stopped for not becoming ready: its exit is a failure, whatever its code
};

/// Something the driver is to do.
struct Decision {
  enum class Kind { start, stop } kind;
  size_t service;      ///< index into services()
  std::string reason;  ///< for the log
};

/// Decides for the services of one host (or of every local network-namespace host).
/// Not thread-safe.
class Supervisor {
 public:
  /// `services` are the ones this supervisor runs, in start order (they must outlive the
  /// supervisor).
  explicit Supervisor(const std::vector<const deploy::ServiceSpec*>& services, Clock clock = {});

  /// What is due now: starts of waiting services whose dependencies are up (ours ready or
  /// done; another host's when `up_elsewhere` says so) and of services whose backoff passed;
  /// stops of services still starting after their ready timeout. Nothing after stop_all().
  std::vector<Decision> decide(const std::function<bool(const std::string&)>& up_elsewhere = {});

  /// The driver started service `i` as process `pid`.
  void started(size_t i, int pid);
  /// Service `i` could not be started (`why`); handled as an exit with code 127.
  void start_failed(size_t i, const std::string& why);
  /// Service `i`'s own status says it is ready or degraded (for its current process).
  void became_up(size_t i);
  /// Service `i`'s process exited with `code` (128 + signal for a signal): restarted after
  /// the policy's delay, done (finite, exit 0), or failed (no restart left). After a stop for
  /// the ready timeout (timed_out()) the exit counts as a failure whatever its code.
  void exited(size_t i, int code);
  /// Service `i` is being stopped because it did not become ready in time.
  void timed_out(size_t i);
  /// From now on nothing starts; exits are stops. Returns the running services' indices in
  /// reverse start order, the order to stop them in.
  std::vector<size_t> stop_all();

  /// True when nothing runs or will run again.
  bool finished() const;
  /// Names of the services that failed.
  std::vector<std::string> failed() const;
  const std::vector<Supervised>& services() const noexcept { return services_; }
  /// The index of service `name`, or services().size().
  size_t index_of(const std::string& name) const;

 private:
  bool dependencies_up(const Supervised& s, const std::function<bool(const std::string&)>& up_elsewhere) const;
  void enter(Supervised& s, ProcessState state, std::string message);

  Clock clock_;
  std::vector<Supervised> services_;
  bool stopping_ = false;
};

}  // namespace msk::launch
