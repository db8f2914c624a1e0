#pragma once
/// \file The plots of a trial's results (SVG): per muscle its fibres' strain over the trial (the
/// band between the least and the most strained fibre, and their mean), and per muscle and
/// coordinate its fibres' moment arms (band and mean over the fibres) and its lines of action's
/// (band and mean over the lines).
#include <analysis/trial_tables.hpp>

#include <filesystem>
#include <vector>

namespace msk::analysis {

/// Writes `<trial>_<muscle>_FibreStrain.svg` for every muscle with fibres and
/// `<trial>_<muscle>_MomentArm_<coordinate>.svg` for every coordinate its lines cross and
/// `<trial>_<muscle>_FibreMomentArm_<coordinate>.svg` for every one its fibres have, into
/// `dir`; returns the files in the order written.
/// \throws io::IoError naming a file that cannot be written.
std::vector<std::filesystem::path> write_plots(const TrialTables& tables, const std::filesystem::path& dir);

}  // namespace msk::analysis
