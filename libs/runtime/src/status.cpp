#include <runtime/status.hpp>

#include <bus/topics.hpp>

#include "notify.hpp"

#include <unistd.h>

#include <cstdlib>

namespace msk::runtime {

const char* to_string(State state) noexcept {
  switch (state) {
    case State::starting:
      return "starting";
    case State::ready:
      return "ready";
    case State::degraded:
      return "degraded";
    case State::stopping:
      return "stopping";
  }
  return "unknown";
}

wire::ServiceState to_wire(State state) noexcept {
  switch (state) {
    case State::starting:
      return wire::ServiceState::SERVICE_STARTING;
    case State::ready:
      return wire::ServiceState::SERVICE_READY;
    case State::degraded:
      return wire::ServiceState::SERVICE_DEGRADED;
    case State::stopping:
      return wire::ServiceState::SERVICE_STOPPING;
  }
  return wire::ServiceState::SERVICE_STARTING;
}

State from_wire(wire::ServiceState state) noexcept {
  switch (state) {
    case wire::ServiceState::SERVICE_STARTING:
      return State::starting;
    case wire::ServiceState::SERVICE_READY:
      return State::ready;
    case wire::ServiceState::SERVICE_DEGRADED:
      return State::degraded;
    case wire::ServiceState::SERVICE_STOPPING:
      return State::stopping;
  }
  return State::starting;
}

std::string instance_name(const std::string& program_service) {
  const char* named = std::getenv("MSK_SERVICE_NAME");
  return named && *named ? named : program_service;
}

StatusPublisher::StatusPublisher(const bus::Participant& participant, const std::string& service,
                                 std::chrono::milliseconds period, Clock clock)
    : service_(instance_name(service)),
      host_(bus::host_name()),
      period_(period),
      clock_(timing::or_steady(std::move(clock))),
      writer_(participant, bus::topics::status, bus::QosProfile::status) {}

bool StatusPublisher::update(const StatusReport& report) {
  std::lock_guard lock(mutex_);
  newest_ = report;
  const auto now = clock_();
  // A degraded state stays up for a period, so that monitors keeping the last sample see it.
  if (last_ && last_->state == State::degraded && report.state != State::degraded && !stopped_ &&
      now - degraded_time_ < period_)
    return false;
  const bool changed =
      !last_ || (stopped_ ? State::stopping : report.state) != last_->state || report.message != last_->message;
  if (!changed && now - last_time_ < period_) return false;
  write_locked(report);
  return true;
}

void StatusPublisher::publish(const StatusReport& report) {
  std::lock_guard lock(mutex_);
  newest_ = report;
  write_locked(report);
}

void StatusPublisher::stop() {
  std::lock_guard lock(mutex_);
  stopped_ = true;
  write_locked(newest_ ? *newest_ : last_.value_or(StatusReport{}));
}

std::optional<StatusReport> StatusPublisher::last() const {
  std::lock_guard lock(mutex_);
  return last_;
}

void StatusPublisher::write_locked(StatusReport report) {
  if (stopped_) report.state = State::stopping;
  std::vector<wire::StatusFigure> figures;
  figures.reserve(report.figures.size());
  for (const auto& f : report.figures) figures.push_back({.name = f.name, .value = f.value, .unit = f.unit});
  writer_.write({.service = service_,
                 .host = host_,
                 .state = to_wire(report.state),
                 .stamp_ns = bus::now_ns(),
                 .model_revision = report.model_revision,
                 .frames_in = report.frames_in,
                 .frames_out = report.frames_out,
                 .frames_dropped = report.frames_dropped,
                 .bad_samples = report.bad_samples,
                 .mean_latency_s = report.mean_latency_s,
                 .message = report.message,
                 .pid = static_cast<int32_t>(getpid()),
                 .frames_missed = report.frames_missed,
                 .last_frame = report.last_frame,
                 .role = report.role,
                 .figures = std::move(figures)});
  last_time_ = clock_();
  if (report.state == State::degraded) degraded_time_ = last_time_;
  // systemd (Type=notify) orders the units that wait for this one on readiness; a degraded
  // service is up too (it does its job, with errors).
  if ((report.state == State::ready || report.state == State::degraded) && !notified_ready_)
    notified_ready_ = true, detail::notify_supervisor("READY=1");
  if (report.state == State::stopping) detail::notify_supervisor("STOPPING=1");
  last_ = std::move(report);
}

}  // namespace msk::runtime
