#pragma once
// The storage files of a trial's tables (TrialTables::write): one function per kind of table,
// each adding the files it wrote and the cells it found missing to `written`.
#include <analysis/trial_tables.hpp>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace msk::analysis {

struct TableWriter {
  std::filesystem::path dir;
  std::string trial;
  const TrialTables& tables;   ///< for the frames' times
  std::vector<uint64_t> rows;  ///< every frame with any figure, in order
  TablesWritten& written;

  /// `<trial>_ik.mot`: the coordinates of the first frame's names, rotations in degrees.
  void coordinates(const std::map<uint64_t, CoordinateRow>& frames, const std::vector<std::string>& text);
  /// `<trial>_MuscleAnalysis_Length.sto` and one `..._MomentArm_<coordinate>.sto` per coordinate.
  void lines(const std::vector<std::string>& order, const std::map<std::string, MuscleFigures>& muscles,
             const std::vector<std::string>& text);
  /// `<trial>_<muscle>_FibreLength` and `_FibreStrain`, `.sto` and `.csv`.
  void fibres(const std::string& muscle, const MuscleFigures& figures);
};

}  // namespace msk::analysis
