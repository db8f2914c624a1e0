#include <launch/supervisor.hpp>

#include <algorithm>
#include <cmath>

namespace msk::launch {
namespace {

std::string exit_text(int code) {
  if (code > 128 && code < 128 + 65) return "killed by signal " + std::to_string(code - 128);
  return "exited " + std::to_string(code);
}

std::chrono::steady_clock::duration seconds(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(s));
}

}  // namespace

const char* to_string(ProcessState state) noexcept {
  switch (state) {
    case ProcessState::waiting:
      return "waiting";
    case ProcessState::starting:
      return "starting";
    case ProcessState::ready:
      return "ready";
    case ProcessState::backoff:
      return "backoff";
    case ProcessState::failed:
      return "failed";
    case ProcessState::done:
      return "done";
    case ProcessState::stopped:
      return "stopped";
  }
  return "unknown";
}

Supervisor::Supervisor(const std::vector<const deploy::ServiceSpec*>& services, Clock clock)
    : clock_(timing::or_steady(std::move(clock))) {
  const auto now = clock_();
  for (const auto* spec : services)
    services_.push_back({.spec = spec, .message = "waiting for its dependencies", .since = now});
}

size_t Supervisor::index_of(const std::string& name) const {
  for (size_t i = 0; i < services_.size(); ++i)
    if (services_[i].spec->name == name) return i;
  return services_.size();
}

bool Supervisor::dependencies_up(const Supervised& s,
                                 const std::function<bool(const std::string&)>& up_elsewhere) const {
  return std::ranges::all_of(s.spec->after, [&](const std::string& dep) {
    const size_t k = index_of(dep);
    if (k >= services_.size()) return up_elsewhere && up_elsewhere(dep);
    const auto state = services_[k].state;
    return state == ProcessState::ready || state == ProcessState::done;
  });
}

std::vector<Decision> Supervisor::decide(const std::function<bool(const std::string&)>& up_elsewhere) {
  std::vector<Decision> out;
  if (stopping_) return out;
  const auto now = clock_();
  for (size_t i = 0; i < services_.size(); ++i) {
    const auto& s = services_[i];
    if (s.state == ProcessState::waiting && dependencies_up(s, up_elsewhere))
      out.push_back({Decision::Kind::start, i, "its dependencies are up"});
    else if (s.state == ProcessState::backoff && now >= s.due)
      out.push_back({Decision::Kind::start, i, "restart " + std::to_string(s.restarts + 1)});
    else if (s.state == ProcessState::starting && now - s.since > seconds(s.spec->ready_timeout_s))
      out.push_back(
          {Decision::Kind::stop, i, "not ready after " + std::to_string(int(s.spec->ready_timeout_s)) + " s"});
  }
  return out;
}

void Supervisor::enter(Supervised& s, ProcessState state, std::string message) {
  s.state = state;
  s.message = std::move(message);
  s.since = clock_();
}

void Supervisor::started(size_t i, int pid) {
  auto& s = services_.at(i);
  if (s.state == ProcessState::backoff) ++s.restarts;
  s.pid = pid;
  enter(s, ProcessState::starting, "started, waiting for its status to say ready");
}

void Supervisor::start_failed(size_t i, const std::string& why) {
  auto& s = services_.at(i);
  if (s.state == ProcessState::backoff) ++s.restarts;
  exited(i, 127);  // a process that never ran: the policy applies as for exit 127
  s.message = "cannot start: " + why + "; " + s.message;
}

void Supervisor::became_up(size_t i) {
  auto& s = services_.at(i);
  if (s.state == ProcessState::starting) enter(s, ProcessState::ready, "its status says it is up");
}

void Supervisor::timed_out(size_t i) { services_.at(i).timed_out = true; }

void Supervisor::exited(size_t i, int code) {
  auto& s = services_.at(i);
  s.pid = 0;
  s.last_exit = code;
  const bool failure = code != 0 || s.timed_out;
  const std::string how =
      s.timed_out ? "not ready after " + std::to_string(int(s.spec->ready_timeout_s)) + " s, stopped" : exit_text(code);
  s.timed_out = false;
  if (stopping_) return enter(s, ProcessState::stopped, "stopped (" + how + ")");
  const auto& policy = s.spec->restart;
  if (!failure && s.spec->finite) return enter(s, ProcessState::done, "finished (exited 0)");
  const bool restart = policy.kind == deploy::RestartPolicy::Kind::always ||
                       (policy.kind == deploy::RestartPolicy::Kind::on_failure && failure);
  if (!restart)
    return enter(s, failure ? ProcessState::failed : ProcessState::done,
                 how + (failure ? " (restart policy " + std::string(deploy::to_string(policy.kind)) + ")" : ""));
  if (policy.max_restarts > 0 && s.restarts >= policy.max_restarts)
    return enter(s, ProcessState::failed,
                 how + "; no restart left (" + std::to_string(s.restarts) + " of " +
                     std::to_string(policy.max_restarts) + " done)");
  const double delay = policy.delay_s(s.restarts + 1);
  enter(s, ProcessState::backoff, how + "; restart in " + std::to_string(delay).substr(0, 4) + " s");
  s.due = s.since + seconds(delay);
}

std::vector<size_t> Supervisor::stop_all() {
  stopping_ = true;
  std::vector<size_t> order;
  for (size_t i = services_.size(); i-- > 0;) {
    auto& s = services_[i];
    if (s.pid > 0)
      order.push_back(i);
    else if (s.state == ProcessState::waiting || s.state == ProcessState::backoff)
      enter(s, ProcessState::stopped, "stopped before it started");
  }
  return order;
}

bool Supervisor::finished() const {
  return std::all_of(services_.begin(), services_.end(), [&](const Supervised& s) {
    return s.state == ProcessState::failed || s.state == ProcessState::done || s.state == ProcessState::stopped ||
           (s.state == ProcessState::waiting && stopping_);
  });
}

std::vector<std::string> Supervisor::failed() const {
  std::vector<std::string> out;
  for (const auto& s : services_)
    if (s.state == ProcessState::failed) out.push_back(s.spec->name);
  return out;
}

}  // namespace msk::launch
