#pragma once
/// \file The inputs of the wrapping benchmark: a patient model and a joint sweep, with for
/// every muscle its rest lines of action and, per frame, its wrapped current lines and the
/// rest → current motions of its origin and insertion bones and of the pelvis and femur.
/// The LHDL hip atlas over lhdl-hip/kinematics/hip_flexion.mot (−10…60°), or the phantom
/// over a synthetic hip flexion sweep (--quick).
#include <geometry/aabb_tree.hpp>
#include <model/patient_model.hpp>

#include <Eigen/Core>

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace bench {

using Lines = std::vector<std::vector<Eigen::Vector3d>>;

/// One frame of the sweep.
struct SweepFrame {
  std::vector<msk::model::Pose> region_motions;  ///< one per model region, model order
  std::map<std::string, double> coordinates;     ///< rad
  /// Per muscle (model order): its wrapped lines of action (LineOfActionSolver).
  std::vector<Lines> lines;
};

/// A model, its sweep and the bones the muscles must not enter.
struct Sweep {
  std::string name;   ///< "lhdl_hip" or "phantom"
  std::string input;  ///< what it is, for the JSON lines
  msk::model::PatientModel model;
  std::vector<Lines> rest_lines;  ///< per muscle, at the rest pose
  std::vector<SweepFrame> frames;
  /// Bone obstacles: region name → AABB tree of its rest mesh (pelvis and femur_r on LHDL).
  std::map<std::string, std::unique_ptr<msk::geometry::AabbTree>> bones;
  /// Index of a region by name. \throws std::invalid_argument when absent.
  size_t region(const std::string& name) const;
};


/// The LHDL hip atlas over hip_flexion.mot. \throws what the manifest and .mot readers throw.
Sweep lhdl_sweep(const std::filesystem::path& data, const std::filesystem::path& repo);

/// The phantom over `frames` frames of hip flexion from −10° to 60°.
Sweep phantom_sweep(int frames);

}  // namespace bench
