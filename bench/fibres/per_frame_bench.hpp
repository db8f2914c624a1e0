#pragma once
/// \file Per-frame cost of the fibres' two update modes for every muscle of a sweep (seed 000
/// §5, seed 001 "Fibre Kinematics"), after one decomposition per muscle:
///   embedded   SurfaceBinding::evaluate on the muscle's deformed surface of the frame (the
///              wrapping service's MuscleDeformer over the sweep's lines of action, computed
///              before the timing)
///   kinematic  KinematicFibres::evaluate from the frame's origin and insertion bone motions
#include "sweep.hpp"

namespace bench {

/// Settings of the per-frame benchmark.
struct PerFrameOptions {
  int fibres = 100;        ///< N of every muscle's decomposition
  int segments = 15;       ///< M
  int frames = 2000;       ///< timed frames, cycling over the sweep (after one untimed pass)
  double target_ms = 0.5;  ///< the issue's target for all muscles' embedded update per frame
};

/// Emits, per mode, one JSON line per muscle (its own time per frame) and one for all muscles
/// together per frame (median, p90, p99; ms).
/// \throws what decompose() and MuscleDeformer throw.
void run_per_frame_bench(const Sweep& sweep, const PerFrameOptions& options);

}  // namespace bench
