#pragma once
/// \file The in-process half of the fusion benchmark: per-frame time of FrameRegistrar::solve
/// and FusionEngine::process on a case, and of MotionRetargeter::step on the gait phantom.
/// Each frame is timed on its own (steady clock) and the median and p99 are printed as
/// JSON lines; the trial is replayed until enough frames have been timed.
#include "cases.hpp"

#include <fusion/engine.hpp>

#include <filesystem>

namespace bench {

/// How many frames to time.
struct ComputeOptions {
  int min_frames = 20000;   ///< timed frames at least (whole passes over the trial)
  int warmup_frames = 200;  ///< untimed frames before them
};

/// Times FrameRegistrar::solve on `c`; prints registration_us (median; p99 alongside).
void bench_registration(const FusionCase& c, const ComputeOptions& o);

/// Times FusionEngine::process (solving as `solver` chooses, joint centres and coordinates)
/// on `c`; prints engine_process_us with the solver used.
void bench_engine(const FusionCase& c, const ComputeOptions& o,
                  msk::fusion::FusionSolver solver = msk::fusion::FusionSolver::automatic);

/// Times whole-model inverse kinematics on gait2392 subject01_walk1 with OpenSim's setup
/// (libs/kinematics; data under `data`); prints inverse_kinematics_us.
void bench_inverse_kinematics(const std::filesystem::path& data, const ComputeOptions& o);

/// Times MotionRetargeter::step on the gait phantom (ankles as feet, contact height 0.09 m,
/// speed 0.05 m/s) retargeted to a skeleton of `scale` times its lengths; prints retarget_us.
void bench_retargeting(const ComputeOptions& o, int phantom_frames, double scale);

}  // namespace bench
