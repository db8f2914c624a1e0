#include <runtime/failover.hpp>

#include <bus/topics.hpp>

#include <cstdlib>

namespace msk::runtime {
namespace {

constexpr std::chrono::milliseconds kClaimPeriod{50};

// Every claim of the group is read (shared ownership, a few kept per poll).
bus::QosSettings claim_qos() {
  return {.reliability = bus::Reliability::reliable, .durability = bus::Durability::volatile_, .history_depth = 16};
}

}  // namespace

FailoverOptions failover_from_environment() {
  FailoverOptions o;
  if (const char* g = std::getenv("MSK_FAILOVER_GROUP"); g != nullptr) o.group = g;
  return o;
}

const char* to_string(FailoverState state) noexcept {
  switch (state) {
    case FailoverState::alone:
      return "";
    case FailoverState::primary:
      return "primary";
    case FailoverState::standby:
      return "standby";
    case FailoverState::taking_over:
      return "taking over";
  }
  return "";
}

FailoverRole::FailoverRole(const bus::Participant& participant, FailoverOptions options, Clock clock)
    : options_(std::move(options)),
      clock_(timing::or_steady(std::move(clock))),
      service_(instance_name(options_.group.empty() ? "service" : options_.group)),
      host_(bus::host_name()),
      strength_(participant.options().streams.ownership_strength) {
  if (options_.group.empty()) return;
  lease_ = bus::participant_lease(participant.options());
  if (options_.margin.count() == 0) options_.margin = lease_;
  retain_ = options_.retain.count() > 0 ? options_.retain : 3 * lease_ + options_.margin;
  writer_ = std::make_unique<bus::Writer<wire::FailoverClaim>>(participant, bus::topics::failover, claim_qos());
  reader_ = std::make_unique<bus::Reader<wire::FailoverClaim>>(participant, bus::topics::failover, claim_qos());
  state_ = FailoverState::primary;  // until a stronger peer claims
}

void FailoverRole::take_claims(std::chrono::steady_clock::time_point now) {
  while (auto c = reader_->try_take()) {
    const auto& claim = c->data;
    if (claim.group != options_.group || (claim.service == service_ && claim.host == host_)) continue;
    peers_[claim.service + "@" + claim.host] = {
        .strength = claim.strength, .last_frame = claim.last_frame, .seen = now};
  }
}

const std::pair<const std::string, FailoverRole::Peer>* FailoverRole::stronger_peer(
    std::chrono::steady_clock::time_point now) const {
  const std::pair<const std::string, Peer>* best = nullptr;
  for (const auto& p : peers_) {
    if (now - p.second.seen > lease_) continue;  // gone, as its data writers are for the readers
    // Equal strengths (a deployment error) are ordered by name, as DDS orders them by GUID.
    const bool stronger = p.second.strength > strength_ || (p.second.strength == strength_ && p.first < service_);
    if (stronger && (!best || p.second.strength > best->second.strength)) best = &p;
  }
  return best;
}

std::optional<uint64_t> FailoverRole::poll(uint64_t newest_frame) {
  if (!enabled()) return std::nullopt;
  const auto now = clock_();
  if (newest_frame != claimed_frame_ || now - claimed_at_ >= kClaimPeriod) {
    writer_->write({.group = options_.group,
                    .service = service_,
                    .host = host_,
                    .strength = strength_,
                    .last_frame = newest_frame,
                    .stamp_ns = bus::now_ns()});
    claimed_at_ = now;
    claimed_frame_ = newest_frame;
  }
  take_claims(now);
  if (const auto* owner = stronger_peer(now)) {
    state_ = FailoverState::standby;
    owner_ = owner->first;
    owner_last_frame_ = owner->second.last_frame;
    return std::nullopt;
  }
  if (state_ == FailoverState::standby) {
    // The owner's claims stopped a lease ago: the readers are moving to this replica.
    state_ = FailoverState::taking_over;
    took_at_ = now;
  }
  if (state_ != FailoverState::taking_over || now - took_at_ < options_.margin) return std::nullopt;
  state_ = FailoverState::primary;
  return owner_last_frame_ + 1 > kResendOverlap ? owner_last_frame_ + 1 - kResendOverlap : 0;
}

ReplicaOptions ReplicaOptions::from_environment() {
  ReplicaOptions o{.failover = failover_from_environment()};
  if (const char* d = std::getenv("MSK_STATE_DIR"); d != nullptr && *d != '\0') o.state_dir = d;
  return o;
}

LastFrameFile ReplicaOptions::frame_file(const std::string& instance) const {
  if (state_dir.empty()) return {};
  return LastFrameFile(state_dir / (instance + ".frame"));
}

void add_stream_health(StatusReport& report, const FrameGaps& gaps, uint64_t last_frame, const FailoverRole& role) {
  report.frames_missed = gaps.missed();
  report.last_frame = last_frame;
  report.role = to_string(role.state());
  if (role.enabled()) report.message += (report.message.empty() ? "" : "; ") + role.describe();
}

std::string FailoverRole::describe() const {
  const std::string strength = " (strength " + std::to_string(strength_) + ")";
  switch (state_) {
    case FailoverState::alone:
      return "";
    case FailoverState::primary:
      return "primary" + strength;
    case FailoverState::standby:
      return (owner_.empty() ? std::string("standby") : "standby of " + owner_) + strength;
    case FailoverState::taking_over:
      return "taking over from " + owner_ + strength;
  }
  return "";
}

}  // namespace msk::runtime
