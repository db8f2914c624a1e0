#pragma once
// The quick run: the pipeline made from a model, every stage a node of this process on its own
// participant (the model published as msk-scaling or msk-model does, msk-fusion's node with
// the user's fusion arguments, msk-wrapping's and msk-fibres' with the options the launched
// pipeline gives them), lossless, with the trial's source and the recorder in this process too.
// The same nodes as the services, so the same recording and the same tables as a launched run.
#include "analysis_deployment.hpp"
#include "pipeline_run.hpp"

#include <bus/participant.hpp>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>

namespace msk::analysis::cli {

/// What the quick run runs.
struct InProcessRun {
  ModelPipeline pipeline;            ///< the model and msk-fusion's arguments
  TrialSource trial;                 ///< a .c3d or .trc file, or the phantom's walk
  std::filesystem::path recording;   ///< the recording of recorded_topics() written
  bus::ParticipantOptions bus;       ///< vendor, domain, config, partition of every participant
  std::chrono::seconds timeout{3600};
  /// (frames through every stage, frames) as they advance.
  std::function<void(uint64_t, uint64_t)> progress;
};

/// Runs `run` until every frame of the trial has come out of every stage and reached the
/// recorder, then closes the recording.
/// \throws std::invalid_argument for a recording as the trial or malformed fusion arguments
///   (naming them); what loading the model or the trial throws (naming the file);
///   std::runtime_error when a stage does not match its peers within 2 minutes, a frame is
///   dropped, a stage fails, or the run is not done within the timeout.
PipelineCounts run_in_process(const InProcessRun& run);

}  // namespace msk::analysis::cli
