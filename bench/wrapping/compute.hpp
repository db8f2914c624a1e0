#pragma once
/// \file Per-frame deformation time of each muscle over a sweep, without and with bone
/// impenetrability, and the CGAL ARAP peer on the same mesh and handles.
#include "sweep.hpp"

#include <string>

namespace bench {

/// What run_deformation_bench times.
struct DeformBenchOptions {
  bool peer = true;         ///< CGAL's ARAP on the same mesh and handles
  int frame_stride = 1;     ///< > 1: every n-th frame of the sweep
  int repeat = 1;           ///< passes over the sweep (more samples for the medians)
  std::string muscle;       ///< only this muscle (empty: every muscle)
  bool plain = true;        ///< time the deformation without bone impenetrability
  bool impenetrable = true; ///< time it with bone impenetrability
};

/// Emits one JSON line per muscle and mode (ms per frame, with the frame's worst volume
/// error, drift, inverted triangles and penetrating vertices), and, when `peer`, the ARAP
/// figure of the same muscle.
/// \throws std::invalid_argument when `muscle` names no muscle of the sweep's model.
void run_deformation_bench(const Sweep& sweep, const DeformBenchOptions& options);

}  // namespace bench
