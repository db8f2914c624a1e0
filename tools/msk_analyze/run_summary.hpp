#pragma once
// The results folder's JSON summary: what was analysed (model, trial, rate), what came out
// (frames, muscles, samples per topic, files, problems) and the run's settings and timings.
#include <analysis/recording_analysis.hpp>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <vector>

namespace msk::analysis::cli {

/// Writes the summary of `r` to `path`, with `run` (settings and timings) under "run".
/// \throws io::IoError naming the file when it cannot be written.
void write_summary(const std::filesystem::path& path, const RecordingAnalysis& r,
                   const std::vector<std::filesystem::path>& plots, const nlohmann::json& run);

}  // namespace msk::analysis::cli
