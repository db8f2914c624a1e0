#pragma once
/// \file The per-frame figures of one trial run through the pipeline, gathered from the
/// pipeline's outputs in any order and written as the tables OpenSim users read: the joint
/// coordinates as `<trial>_ik.mot`, the lines of action as MuscleAnalysis storage files
/// (`<trial>_MuscleAnalysis_Length.sto`, one `<trial>_MuscleAnalysis_MomentArm_<coordinate>.sto`
/// per coordinate a line crosses), and per muscle its fibres' lengths and strains, one column
/// per fibre (`.sto` and `.csv`), and the fibres' moment arms per coordinate when given. Rows are frames in index order
/// at time start + index / rate (the trial's own clock: a TRC's first time, say); values are written as the shortest
/// text that reads back as the same double, so the same figures give byte-identical files however they arrived.
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace msk::analysis {

/// One line of action of one muscle at one frame.
struct LineFigures {
  std::string name;                             ///< the line's name (an OpenSim muscle's for an .osim model)
  double length_m = 0;                          ///< path length (m)
  std::map<std::string, double> moment_arms_m;  ///< per coordinate crossed: −∂l/∂q (m, or m/m)
};

/// One frame's coordinates, by name (rad for rotations, m for translations).
struct CoordinateRow {
  std::vector<std::string> names;
  std::vector<double> values;
};

/// Everything gathered of one muscle, by frame index.
struct MuscleFigures {
  std::map<uint64_t, std::vector<LineFigures>> lines;
  std::map<uint64_t, std::vector<double>> fibres;  ///< fibre lengths (m), one per fibre
  std::vector<double> rest_lengths;                ///< the fibres' rest lengths (m)
  /// Per frame and coordinate, each fibre's moment arm −dl/dq (m), one per fibre.
  std::map<uint64_t, std::map<std::string, std::vector<double>>> fibre_moment_arms;
};

/// What write() wrote, and what it found missing.
struct TablesWritten {
  std::vector<std::filesystem::path> files;  ///< in the order written
  size_t frames = 0;                         ///< rows of the longest table
  size_t missing_cells = 0;                  ///< cells written as nan: a frame a stage did not deliver
};

/// Gathers figures per frame; thread-compatible (one writer at a time).
class TrialTables {
 public:
  /// \param trial the stem of every file name (e.g. "walking_1").
  /// \param rate_hz frames per second of the trial.
  /// \param start_s the time of frame 0 (s): frame i is at start_s + i / rate_hz.
  /// \throws std::invalid_argument for an empty trial name, one holding '/' or whitespace, a
  ///   rate that is not positive and finite, or a start that is not finite.
  TrialTables(std::string trial, double rate_hz, double start_s = 0);

  /// The model's muscle order (columns follow it; muscles not listed come after, by name).
  void set_muscle_order(std::vector<std::string> muscles) { muscle_order_ = std::move(muscles); }

  /// Frame `frame`'s coordinates (rad for rotations, m for translations), by name.
  /// \throws std::invalid_argument when the sizes differ or a name is empty.
  void add_coordinates(uint64_t frame, const std::vector<std::string>& names, const std::vector<double>& values);

  /// Frame `frame`'s lines of action of `muscle` (replacing any given before).
  void add_lines(uint64_t frame, const std::string& muscle, std::vector<LineFigures> lines);

  /// Frame `frame`'s fibre lengths of `muscle` and their rest lengths (m), one per fibre, and
  /// per coordinate the fibres' moment arms (m, one per fibre; none when not computed).
  /// \throws std::invalid_argument when the sizes differ or a rest length is not positive.
  void add_fibres(uint64_t frame, const std::string& muscle, std::vector<double> lengths,
                  const std::vector<double>& rest_lengths, std::map<std::string, std::vector<double>> moment_arms = {});

  /// Writes every table into `dir` (created): `<trial>_ik.mot` when coordinates were given (in
  /// degrees for rotations, as OpenSim's IK tool writes it); `<trial>_MuscleAnalysis_Length.sto`
  /// and `..._MomentArm_<coordinate>.sto` when lines were given (one column per line, 0 where
  /// the line does not cross the coordinate, as OpenSim's MuscleAnalysis writes them); per
  /// muscle with fibres `<trial>_<muscle>_FibreLength`, `_FibreStrain` and, with moment arms,
  /// `_FibreMomentArm_<coordinate>` (`.sto` and `.csv`).
  /// \throws io::IoError naming the file when one cannot be written.
  TablesWritten write(const std::filesystem::path& dir) const;

  /// Frames with any figure, in index order.
  std::vector<uint64_t> frames() const;
  /// Muscles with lines or fibres, in column order.
  std::vector<std::string> muscles() const;
  /// Everything gathered of `muscle`; nullptr for a muscle without figures.
  const MuscleFigures* figures(const std::string& muscle) const;
  /// The trial's name and rate.
  const std::string& trial() const { return trial_; }
  double rate_hz() const { return rate_hz_; }
  /// The time of frame `frame` (s).
  double time_of(uint64_t frame) const { return start_s_ + static_cast<double>(frame) / rate_hz_; }

 private:
  std::string trial_;
  double rate_hz_;
  double start_s_;
  std::vector<std::string> muscle_order_;
  std::map<uint64_t, CoordinateRow> coordinates_;
  std::map<std::string, MuscleFigures> muscles_;
};

}  // namespace msk::analysis
