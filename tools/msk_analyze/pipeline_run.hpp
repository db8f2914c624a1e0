#pragma once
// Runs an analysis deployment under msk-launch until every frame of the trial has come out of
// every stage, then stops the recorder and the launcher. Progress comes from the services' own
// status (status/services); completion is counted, not timed.
#include <bus/participant.hpp>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>

namespace msk::analysis::cli {

struct PipelineRun {
  std::filesystem::path deployment;  ///< the file msk-analyze wrote
  std::filesystem::path deploy_dir;  ///< ${deploy} and the base of relative config paths
  std::filesystem::path log_dir;     ///< the services' logs and the launcher's
  std::string data_root;             ///< ${data}; empty: the launcher's default
  bus::ParticipantOptions bus;       ///< how msk-analyze itself joins the deployment's bus
  uint64_t frames = 0;               ///< frames of the trial
  bool surfaces_deformed = true;     ///< whether muscle/mesh is written (msk-wrapping deforms)
  std::chrono::seconds timeout{3600};
  /// (frames through every stage, frames) as they advance.
  std::function<void(uint64_t, uint64_t)> progress;
};

/// What the stages counted when every frame was through.
struct PipelineCounts {
  uint64_t sent = 0, fused = 0, surfaces = 0, fibre_sets = 0, dropped = 0;
  size_t muscles = 0;          ///< muscles of the model (each has lines of action)
  size_t muscle_surfaces = 0;  ///< of them, with a surface (deformed, decomposed into fibres)
  double seconds = 0;          ///< from the first frame sent to the last fibre set
};

/// Frames through every stage when they counted `c`: per frame a deformed surface per muscle
/// with one (else its line set), and, when fibres run on surfaces, its fibre set.
uint64_t frames_through(const PipelineCounts& c, bool fibres_run);

/// What the stages wrote per topic when they counted `c`: region poses and joints per frame
/// fused, lines per muscle and frame, the deformed surfaces (when `surfaces_deformed`) and the
/// fibre sets. The status saying a stage is done can overtake that stage's last samples on
/// their way to the recorder, so a run stops its recorder only once these have arrived.
std::map<std::string, uint64_t> samples_written(const PipelineCounts& c, bool surfaces_deformed);

/// The first topic of `written` of which `recorded` has fewer samples, as "topic: n of m";
/// empty when every sample arrived.
std::string recording_short_of(const std::map<std::string, uint64_t>& recorded,
                               const std::map<std::string, uint64_t>& written);

/// Runs `run`. \throws std::runtime_error naming what did not happen (the launcher exited, a
///   stage fell behind for longer than the timeout, the recorder did not receive what the
///   stages wrote or did not stop), with the log folder to look in.
PipelineCounts run_pipeline(const PipelineRun& run);

}  // namespace msk::analysis::cli
