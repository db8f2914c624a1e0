#pragma once
/// \file Hot standby by DDS exclusive ownership (docs/architecture.md, "Several hosts, shards
/// and failover"). The replicas of a failover group (a fusion, a wrapping shard, a fibres shard
/// on several hosts) all process every frame and publish it; each writes with its participant's
/// ownership strength and liveliness lease (bus::StreamSettings), so readers take each instance
/// from the strongest live replica. Readers move to the standby only once the dead primary's
/// lease has run out, and drop what the standby wrote before that; so each replica keeps what
/// it wrote for a while, and a replica that takes the group over resends what came after the
/// previous owner's last claimed frame. Each replica claims (status/failover) its strength and
/// newest frame every 50 ms; a peer whose claims stop for a lease is gone, as its data writers
/// are for the data readers, so every replica names the same owner as the readers do: the
/// strongest live one. (The claims go with shared ownership: a Fast DDS reader does not apply
/// ownership between a local and a remote writer.)
#include <runtime/frame_gaps.hpp>
#include <runtime/status.hpp>

#include <bus/participant.hpp>
#include <bus/reader.hpp>
#include <bus/writer.hpp>
#include <wire/types.hpp>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <string>

namespace msk::runtime {

/// How a replica takes part in its failover group.
struct FailoverOptions {
  std::string group;  ///< the service name the replicas share; empty: not replicated
  /// How long after its own claims come back (the previous owner's lease ran out at this
  /// replica) it waits before resending, so that every data reader has moved over too (each
  /// vendor times the lease out by its own clock); 0: one lease.
  std::chrono::milliseconds margin{0};
  /// How long written samples are kept for a resend; 0: three leases plus the margin.
  std::chrono::milliseconds retain{0};
};

/// The group from $MSK_FAILOVER_GROUP (empty when unset), default margin and retention.
FailoverOptions failover_from_environment();

enum class FailoverState {
  alone,        ///< not in a group
  primary,      ///< readers take this replica's data
  standby,      ///< another, stronger replica's data is taken
  taking_over,  ///< the owner's lease ran out here; resending after the margin
};

/// "", "primary", "standby", "taking over".
const char* to_string(FailoverState state) noexcept;

/// Frames resent after a takeover before the previous owner's last claimed frame: what it
/// claimed may still have been in flight when it died.
inline constexpr uint64_t kResendOverlap = 8;

/// One replica's part in its group. Not thread-safe: the node's spinning thread uses it.
class FailoverRole {
 public:
  /// Creates the claim writer and reader (none when options.group is empty).
  /// \throws bus::BusError.
  FailoverRole(const bus::Participant& participant, FailoverOptions options, Clock clock = {});

  bool enabled() const noexcept { return writer_ != nullptr; }
  /// How long data writers keep what they wrote (0 when not enabled).
  std::chrono::milliseconds retain() const noexcept { return retain_; }

  /// Takes the group's claims and publishes this replica's (at most every 50 ms, and when
  /// `newest_frame`, the newest frame index every one of its data instances has written,
  /// moved on). Returns, once per takeover and when the margin has passed, the first frame
  /// index the data writers must resend what they kept from (RetainingWriter::resend_from).
  std::optional<uint64_t> poll(uint64_t newest_frame);

  FailoverState state() const noexcept { return state_; }
  /// "primary", "standby of NAME@HOST", "taking over from NAME@HOST" with the strength.
  std::string describe() const;

 private:
  struct Peer {
    int32_t strength = 0;
    uint64_t last_frame = 0;
    std::chrono::steady_clock::time_point seen{};
  };
  void take_claims(std::chrono::steady_clock::time_point now);
  /// The strongest peer claiming within a lease, if it is stronger than this replica.
  const std::pair<const std::string, Peer>* stronger_peer(std::chrono::steady_clock::time_point now) const;

  FailoverOptions options_;
  Clock clock_;
  std::string service_, host_;
  int32_t strength_ = 0;
  std::chrono::milliseconds lease_{0}, retain_{0};
  std::unique_ptr<bus::Writer<wire::FailoverClaim>> writer_;
  std::unique_ptr<bus::Reader<wire::FailoverClaim>> reader_;
  FailoverState state_ = FailoverState::alone;
  std::map<std::string, Peer> peers_;  ///< by "NAME@HOST"
  std::string owner_;                  ///< the peer readers take (standby) or took (taking over)
  uint64_t owner_last_frame_ = 0;
  std::chrono::steady_clock::time_point took_at_{}, claimed_at_{};
  uint64_t claimed_frame_ = 0;
};

/// A frame stream writer that keeps what it wrote for FailoverRole::retain(), to resend it
/// after a takeover. `key_of` names a sample's instance (subject, subject/muscle);
/// `frame_of` gives its frame index. Thread-safe (workers may write).
template <class T>
class RetainingWriter {
 public:
  RetainingWriter(const bus::Participant& participant, const std::string& topic, const bus::QosSettings& qos,
                  std::chrono::milliseconds retain, std::function<std::string(const T&)> key_of)
      : writer_(participant, topic, qos), retain_(retain), key_of_(std::move(key_of)) {}

  /// Writes `sample` (bus::Writer::write) and keeps a copy while retaining.
  void write(const T& sample) {
    writer_.write(sample);
    if (retain_.count() == 0) return;
    const auto now = std::chrono::steady_clock::now();
    std::lock_guard lock(mutex_);
    kept_.push_back({now, sample});
    newest_[key_of_(sample)] = {now, sample.header.frame_index};
    while (!kept_.empty() && now - kept_.front().at > retain_) kept_.pop_front();
  }

  /// The newest frame index every instance written within the retention has reached (the
  /// least of their newest), or none before the first write.
  std::optional<uint64_t> newest_frame() const {
    std::lock_guard lock(mutex_);
    const auto now = std::chrono::steady_clock::now();
    std::optional<uint64_t> least;
    for (const auto& [key, n] : newest_)
      if (now - n.at <= retain_ && (!least || n.frame < *least)) least = n.frame;
    return least;
  }

  /// Writes again, oldest first, every kept sample of frame index `first` or later; returns
  /// how many.
  size_t resend_from(uint64_t first) {
    std::deque<Kept> again;
    {
      std::lock_guard lock(mutex_);
      for (const auto& k : kept_)
        if (k.sample.header.frame_index >= first) again.push_back(k);
    }
    for (const auto& k : again) writer_.write(k.sample);
    return again.size();
  }

  bus::Writer<T>& writer() noexcept { return writer_; }
  const bus::Writer<T>& writer() const noexcept { return writer_; }

 private:
  struct Kept {
    std::chrono::steady_clock::time_point at;
    T sample;
  };
  struct Newest {
    std::chrono::steady_clock::time_point at;
    uint64_t frame = 0;
  };
  bus::Writer<T> writer_;
  std::chrono::milliseconds retain_;
  std::function<std::string(const T&)> key_of_;
  mutable std::mutex mutex_;
  std::deque<Kept> kept_;
  std::map<std::string, Newest> newest_;
};

/// How a per-frame service is placed among its peers: its failover group (if replicated) and
/// the folder of its frame file (where a restarted process learns where the one before
/// stopped). Nodes take it in their options; mains fill it with from_environment().
struct ReplicaOptions {
  FailoverOptions failover;
  std::filesystem::path state_dir;  ///< LastFrameFile folder; empty: none

  /// $MSK_FAILOVER_GROUP and $MSK_STATE_DIR.
  static ReplicaOptions from_environment();
  /// The frame file of instance `instance` in state_dir (no file when empty).
  /// \throws std::runtime_error when it cannot be opened.
  LastFrameFile frame_file(const std::string& instance) const;
};

/// Adds to `report` what a per-frame service says of its streams: the input frames missed,
/// the newest frame put out, its failover role (in the role and at the end of the message).
void add_stream_health(StatusReport& report, const FrameGaps& gaps, uint64_t last_frame, const FailoverRole& role);

/// The least of the writers' newest frames (RetainingWriter::newest_frame), 0 when none wrote.
template <class... W>
uint64_t newest_frame_of(const W&... writers) {
  std::optional<uint64_t> least;
  for (const auto& n : {writers.newest_frame()...})
    if (n && (!least || *n < *least)) least = n;
  return least.value_or(0);
}

/// Readers matched by the writers (RetainingWriter) in all: what a stage stores in its frame
/// file for ResumeGate.
template <class... W>
size_t matched_readers(const W&... writers) {
  return (writers.writer().matched() + ...);
}

/// True while `gate` holds a restarted stage's output: waits (up to `timeout`, at most 50 ms)
/// for another reader to match the first writer, then asks the gate with every writer's
/// readers. A stage calls it before taking input and takes none while it returns true.
template <class W, class... More>
bool holding_output(ResumeGate& gate, std::chrono::milliseconds timeout, const W& first, const More&... more) {
  if (gate.is_open() || gate.open(matched_readers(first, more...))) return false;  // open: no vendor call
  const size_t now = first.writer().matched();
  first.writer().wait_for_matched(now + 1, std::min(timeout, std::chrono::milliseconds(50)));
  return !gate.open(matched_readers(first, more...));
}

}  // namespace msk::runtime
