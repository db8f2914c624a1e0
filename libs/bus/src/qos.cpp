#include <bus/qos.hpp>

namespace bus {

QosSettings qos_for(QosProfile profile, int32_t stream_depth) noexcept {
  switch (profile) {
    case QosProfile::model:
      return {.reliability = Reliability::reliable, .durability = Durability::transient_local, .history_depth = 1};
    case QosProfile::stream:
      return {.reliability = Reliability::reliable,
              .durability = Durability::volatile_,
              .history_depth = stream_depth > 0 ? stream_depth : 1,
              .frame_stream = true};
    case QosProfile::status:
      return {.reliability = Reliability::best_effort,
              .durability = Durability::volatile_,
              .history_depth = 1,
              .liveliness_lease = std::chrono::milliseconds(3000)};
  }
  return {};
}

}  // namespace bus
