#pragma once
/// \file The QoS of every topic role, kept in one place (docs/topics.md, "QoS profiles").
#include <chrono>
#include <cstdint>

namespace bus {

/// The role a topic plays; each role maps to one QoS.
enum class QosProfile {
  model,   ///< reliable, transient-local, keep-last 1 per instance: late joiners get the model
  stream,  ///< reliable, volatile, keep-last N: per-frame samples (ParticipantOptions::streams)
  status,  ///< best-effort, volatile, keep-last 1, automatic liveliness
};

enum class Reliability { best_effort, reliable };
enum class Durability { volatile_, transient_local };
/// Exclusive: a reader takes each instance from its strongest live writer only (failover).
enum class Ownership { shared, exclusive };

/// The resolved policies both backends apply. Durability is always set explicitly
/// because the vendors' defaults differ (see docs/interop.md).
struct QosSettings {
  Reliability reliability = Reliability::reliable;
  Durability durability = Durability::volatile_;
  int32_t history_depth = 1;                      ///< keep-last depth per instance; 0 means keep-all
  std::chrono::milliseconds liveliness_lease{0};  ///< 0: infinite
  Ownership ownership = Ownership::shared;
  int32_t ownership_strength = 0;  ///< a writer's, under exclusive ownership
  /// A per-frame stream (QosProfile::stream): its endpoints follow the participant's stream
  /// mode and failover settings (ParticipantOptions::streams).
  bool frame_stream = false;
};

/// The policies for a role. `stream_depth` is the keep-last depth of stream topics.
QosSettings qos_for(QosProfile profile, int32_t stream_depth = 8) noexcept;

/// `q` with a keep-all history, for a reader that must see every sample of a stream (a
/// keep-last history drops the oldest when a burst arrives while the reader is busy).
inline QosSettings keep_all(QosSettings q) noexcept {
  q.history_depth = 0;
  return q;
}

}  // namespace bus
