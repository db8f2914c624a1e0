#pragma once
/// \file Per-frame deformation time of each muscle over a sweep, without and with bone
/// impenetrability, and the CGAL ARAP peer on the same mesh and handles.
#include "sweep.hpp"

namespace bench {

/// Emits one JSON line per muscle and mode (ms per frame, with the frame's worst volume
/// error, drift, inverted triangles and penetrating vertices), and, when `peer`, the ARAP
/// figure of the same muscle. `frame_stride` > 1 uses every n-th frame.
void run_deformation_bench(const Sweep& sweep, bool peer, int frame_stride);

}  // namespace bench
