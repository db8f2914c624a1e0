#pragma once
// One per-frame item of the scene: its header part (JSON, with stand-ins for its arrays) and
// its arrays, as the bridge last received it.
#include <viewer/message.hpp>
#include <viewer/scene.hpp>

#include <nlohmann/json.hpp>

#include <utility>
#include <vector>

namespace msk::viewer {

struct Scene::Item {
  nlohmann::json meta;  ///< the item's part of a frame header, arrays left out
  /// Arrays and where in `meta` their references go.
  std::vector<std::pair<nlohmann::json::json_pointer, Array>> arrays;
  uint64_t updates = 0;  ///< samples applied to this item so far
  uint64_t frame = 0;
  double source_stamp_ms = 0;
};

/// Milliseconds since the Unix epoch of a stamp in nanoseconds.
inline double stamp_ms(int64_t ns) { return static_cast<double>(ns) * 1e-6; }

}  // namespace msk::viewer
