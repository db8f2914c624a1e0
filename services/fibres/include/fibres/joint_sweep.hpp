#pragma once
/// \file A joint sweep in kinematic mode (seed 001, "Simulations and Validations of Muscle
/// Moment Arms"): the model driven through a table of coordinates (an OpenSim .mot), every
/// fibre's length at every pose, and every fibre's moment arm about one coordinate by tendon
/// excursion; with its reports (CSV, an SVG plot, seed 001 Table 2's summary).
#include <fibres/kinematic.hpp>

#include <io/mot.hpp>
#include <model/patient_model.hpp>

#include <Eigen/Core>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace msk::fibres {

/// The poses of a sweep: coordinate values (rad or m) by name, one map per pose.
using SweepPoses = std::vector<std::map<std::string, double>>;

/// The poses of a coordinate trial (an OpenSim .mot as io::read_mot gives it): one map of every
/// column's value per row.
SweepPoses sweep_poses(const io::CoordinateTrial& trial);

/// One muscle over a sweep.
struct MuscleSweep {
  std::string muscle;
  std::string coordinate;          ///< the coordinate the moment arms are about
  std::vector<double> angles_rad;  ///< that coordinate at each pose
  Eigen::MatrixXd lengths_m;       ///< poses × fibres
  Eigen::MatrixXd moment_arms_m;   ///< poses × fibres, −dl/dθ of each fibre's quartic fit
};

/// Drives `fibres` (the muscle's rest fibres, blended between its origin and insertion regions
/// with parameter `a`) through `poses` and computes lengths and moment arms about `coordinate`.
/// \throws std::invalid_argument when the muscle or one of its regions is not in the model,
///   the coordinate is missing from a pose, or there are fewer than 5 distinct angles; as
///   model::region_motions for bad coordinate values.
MuscleSweep sweep_muscle(const model::PatientModel& model, const model::Muscle& muscle, const FibreFrame& fibres,
                         double a, const SweepPoses& poses, const std::string& coordinate);

/// Seed 001 Table 2's figures for one muscle and task: min, max, and mean (sd) over the
/// fibres of each fibre's mean moment arm across the range (m).
struct MomentArmSummary {
  double min = 0, max = 0, mean = 0, sd = 0;
};

/// Seed 001 Table 2's row "highly discretized muscles" (converted to m) for a muscle (psoas,
/// iliacus, gluteus maximus or medius; a side suffix is ignored) about hip_flexion,
/// hip_adduction or hip_rotation (a side suffix is ignored); nullopt for anything else.
std::optional<MomentArmSummary> seed_table2(std::string_view muscle, std::string_view coordinate);

/// The summary of a sweep's moment arms.
/// \throws std::invalid_argument when the sweep is empty.
MomentArmSummary summarise(const MuscleSweep& sweep);

/// Writes one row per pose and fibre: muscle, coordinate, pose, angle_deg, fibre, length_m,
/// moment_arm_m. \throws io::IoError (via std::runtime_error) when the file cannot be written.
void write_sweep_csv(const std::filesystem::path& path, const std::vector<MuscleSweep>& sweeps);

/// Writes an SVG plot of moment arm (cm) against angle (deg): for each muscle the band between
/// the smallest and largest fibre moment arm at each angle, and the fibres' mean as a line.
/// \throws std::runtime_error when the file cannot be written; std::invalid_argument when
///   there is nothing to plot.
void write_moment_arm_svg(const std::filesystem::path& path, const std::vector<MuscleSweep>& sweeps,
                          const std::string& title);

}  // namespace msk::fibres
