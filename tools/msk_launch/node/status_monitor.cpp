#include "status_monitor.hpp"

#include <runtime/status.hpp>

#include <bus/topics.hpp>

#include <algorithm>

namespace msk::launch {
namespace {

wire::ProcessState to_wire(ProcessState s) {
  switch (s) {
    case ProcessState::waiting:
      return wire::ProcessState::PROCESS_WAITING;
    case ProcessState::starting:
      return wire::ProcessState::PROCESS_STARTING;
    case ProcessState::ready:
      return wire::ProcessState::PROCESS_READY;
    case ProcessState::backoff:
      return wire::ProcessState::PROCESS_BACKOFF;
    case ProcessState::failed:
      return wire::ProcessState::PROCESS_FAILED;
    case ProcessState::done:
      return wire::ProcessState::PROCESS_DONE;
    case ProcessState::stopped:
      return wire::ProcessState::PROCESS_STOPPED;
  }
  return wire::ProcessState::PROCESS_WAITING;
}

ProcessState from_wire(wire::ProcessState s) {
  switch (s) {
    case wire::ProcessState::PROCESS_WAITING:
      return ProcessState::waiting;
    case wire::ProcessState::PROCESS_STARTING:
      return ProcessState::starting;
    case wire::ProcessState::PROCESS_READY:
      return ProcessState::ready;
    case wire::ProcessState::PROCESS_BACKOFF:
      return ProcessState::backoff;
    case wire::ProcessState::PROCESS_FAILED:
      return ProcessState::failed;
    case wire::ProcessState::PROCESS_STOPPED:
      return ProcessState::stopped;
    case wire::ProcessState::PROCESS_DONE:
      return ProcessState::done;
  }
  return ProcessState::waiting;
}

void fill_from_status(Row& r, const wire::ServiceStatus& s) {
  r.state = runtime::to_string(runtime::from_wire(s.state));
  r.frames_in = s.frames_in, r.frames_out = s.frames_out, r.frames_dropped = s.frames_dropped;
  r.bad_samples = s.bad_samples, r.model_revision = s.model_revision;
  r.frames_missed = s.frames_missed, r.last_frame = s.last_frame, r.role = s.role;
  r.latency_ms = s.mean_latency_s * 1e3;
  r.figures.clear();
  for (const auto& f : s.figures) r.figures.push_back({.name = f.name, .value = f.value, .unit = f.unit});
  if (r.message.empty() || r.process == "ready") r.message = s.message;
  if (r.process.empty()) r.pid = s.pid;  // a supervised row shows the running process only
}

}  // namespace

bool is_up(const wire::ServiceStatus& status) noexcept {
  return status.state == wire::ServiceState::SERVICE_READY || status.state == wire::ServiceState::SERVICE_DEGRADED;
}

StatusMonitor::StatusMonitor(const bus::Participant& participant)
    : services_(participant, bus::topics::status, bus::QosProfile::status),
      launch_(participant, bus::topics::launch, bus::QosProfile::status) {}

void StatusMonitor::spin(std::chrono::milliseconds timeout) {
  const auto now = std::chrono::steady_clock::now();
  auto first = services_.take(timeout);
  auto keep = [&](wire::ServiceStatus&& s) {
    auto key = std::make_pair(s.service, s.host);
    statuses_[std::move(key)] = {std::move(s), now};
  };
  if (first) keep(std::move(first->data));
  while (auto s = services_.try_take()) keep(std::move(s->data));
  while (auto s = launch_.try_take()) supervised_[{s->data.service, s->data.host}] = std::move(s->data);
}

const wire::ServiceStatus* StatusMonitor::status(const std::string& service, const std::string& host) const {
  const auto it = statuses_.find({service, host});
  return it == statuses_.end() ? nullptr : &it->second.status;
}

bool StatusMonitor::up(const std::string& service, std::chrono::milliseconds fresh) const {
  const auto now = std::chrono::steady_clock::now();
  for (const auto& [key, seen] : statuses_) {
    if (key.first == service && now - seen.at <= fresh && is_up(seen.status)) return true;
  }
  return false;
}

std::vector<Row> StatusMonitor::rows() const {
  std::map<std::pair<std::string, std::string>, Row> rows;
  for (const auto& [key, s] : supervised_) {
    Row& r = rows[{key.second, key.first}];
    r.service = s.service, r.host = s.host, r.process = to_string(from_wire(s.state)), r.pid = s.pid;
    r.restarts = s.restarts, r.last_exit = s.last_exit, r.message = s.message;
  }
  for (const auto& [key, seen] : statuses_) {
    Row& r = rows[{key.second, key.first}];
    // A status of a process the supervisor has since replaced says nothing of the new one.
    if (!r.process.empty() && r.pid > 0 && seen.status.pid != r.pid) continue;
    r.service = key.first, r.host = key.second;
    fill_from_status(r, seen.status);
  }
  std::vector<Row> out;
  for (auto& [key, r] : rows) out.push_back(std::move(r));
  return out;
}

std::vector<Row> supervised_rows(const Supervisor& supervisor, const StatusMonitor* monitor) {
  std::vector<Row> rows;
  for (const auto& s : supervisor.services()) {
    Row r{.service = s.spec->name,
          .host = s.spec->host,
          .process = to_string(s.state),
          .pid = s.pid,
          .restarts = s.restarts,
          .last_exit = s.last_exit,
          .message = s.message};
    const auto* st = monitor ? monitor->status(s.spec->name, s.spec->host) : nullptr;
    if (st && (s.pid == 0 || st->pid == s.pid)) fill_from_status(r, *st);
    rows.push_back(std::move(r));
  }
  return rows;
}

LaunchStatusWriter::LaunchStatusWriter(const bus::Participant& participant, std::string deployment)
    : writer_(participant, bus::topics::launch, bus::QosProfile::status), deployment_(std::move(deployment)) {}

void LaunchStatusWriter::update(const Supervisor& supervisor) {
  std::vector<std::pair<ProcessState, int>> now_states;
  for (const auto& s : supervisor.services()) now_states.emplace_back(s.state, s.pid);
  const auto now = std::chrono::steady_clock::now();
  if (now_states == last_ && now - last_time_ < std::chrono::seconds(1)) return;
  last_ = std::move(now_states);
  last_time_ = now;
  for (const auto& s : supervisor.services())
    writer_.write({.deployment = deployment_,
                   .service = s.spec->name,
                   .host = s.spec->host,
                   .program = s.spec->program,
                   .state = to_wire(s.state),
                   .pid = s.pid,
                   .restarts = s.restarts,
                   .last_exit = s.last_exit,
                   .stamp_ns = bus::now_ns(),
                   .message = s.message});
}

}  // namespace msk::launch
