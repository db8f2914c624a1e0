#pragma once
/// \file A recording of a pipeline run (MCAP, as msk-bag writes it) turned into a trial's results
/// folder: the tables of TrialTables from motion/joints, muscle/lines and muscle/fibres, and the
/// deformed surfaces (muscle/mesh, with the triangles of model/meshes) and fibres as VTP series
/// with one `.pvd` per muscle (`surfaces/`, `fibres/`). The recording is read twice: first the
/// model (ModelInfo, MeshPart, MarkerSet), then the frames, so the order the recorder received
/// them in does not matter.
#include <analysis/trial_tables.hpp>

#include <array>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace msk::analysis {

/// How analyse_recording reads and writes.
struct RecordingAnalysisOptions {
  std::string trial;     ///< file name stem of the tables (e.g. "walking_1"); not empty
  double rate_hz = 0;    ///< frames per second; 0: the recording's motion/marker_set's
  double start_s = 0;    ///< the time of frame 0 (s)
  bool surfaces = true;  ///< write the deformed surfaces' VTP series
  bool fibres = true;    ///< write the fibres' VTP series
  /// Only frames whose time lies in [first, last] (s, inclusive; an OpenSim IK setup's
  /// time_range); none: every frame.
  std::optional<std::array<double, 2>> time_range = {};
  /// Called after each message of the second pass with (messages read, messages in the recording).
  std::function<void(uint64_t, uint64_t)> progress = {};
};

/// What the recording held and what was written.
struct RecordingAnalysis {
  std::string subject;                      ///< the model's subject (ModelInfo), empty when none was recorded
  uint32_t model_revision = 0;              ///< its revision
  std::string model_source;                 ///< ModelInfo.source
  double rate_hz = 0;                       ///< the rate used
  std::map<std::string, uint64_t> samples;  ///< per topic: samples used
  std::vector<std::string> problems;        ///< samples skipped, each naming topic and frame
  TablesWritten tables;
  std::vector<std::filesystem::path> series;  ///< the .pvd files
  TrialTables figures;                        ///< every figure read (for plots and summaries)
};

/// Reads `files` (one recording, split files in order) and writes the results into `dir`.
/// A sample that does not decode or does not fit (a deformed surface of another vertex count
/// than its rest mesh, a fibre set whose sizes disagree) is skipped and named in `problems`.
/// \throws std::invalid_argument when no rate is given and none was recorded, or for a bad
///   trial name; mcap::IoError / mcap::FormatError / recorder::RecorderError as
///   recorder::read_recording; io::IoError when an output cannot be written.
RecordingAnalysis analyse_recording(const std::vector<std::filesystem::path>& files, const std::filesystem::path& dir,
                                    const RecordingAnalysisOptions& options);

}  // namespace msk::analysis
