#pragma once
/// \file The retargeting skeleton of a patient model: a root point, one point per joint
/// centre, an end point per leaf region, each owned by the region that carries it.
#include <fusion/registration.hpp>
#include <fusion/retargeting.hpp>
#include <model/patient_model.hpp>

#include <map>
#include <string>
#include <vector>

namespace msk::fusion {

/// A skeleton tied to model regions.
struct ModelSkeleton {
  Skeleton skeleton;
  std::vector<Eigen::Vector3d> rest;  ///< per point, rest-pose model frame (m)
  std::vector<int> owner;             ///< per point: the region index carrying it (the child for joints)
  std::vector<int> joint;             ///< per point: the model joint index, or -1
  std::vector<int> joint_parent;      ///< per point: the joint's parent region index, or -1
  /// Per region: its proximal point and the point its direction is taken to (-1: none).
  std::vector<int> proximal, distal;
  /// Rest distances: the target segment lengths of the patient model.
  std::vector<double> rest_lengths() const;
};

/// Options of the model skeleton.
struct ModelSkeletonOptions {
  /// End point of a leaf region: the mean of these landmarks (region → names). Default: the
  /// mean of the region's landmarks at ≥ 90 % of the largest distance from its proximal joint;
  /// for a region without landmarks, of its bone meshes' vertices so; a leaf with neither has
  /// no end point (and keeps its own motion when retargeted).
  std::map<std::string, std::vector<std::string>> end_landmarks;
};

/// Builds the skeleton of `model`.
/// \throws std::invalid_argument when the root region has no landmarks, or an end landmark is
///   not on its region.
ModelSkeleton make_model_skeleton(const model::PatientModel& model, const ModelSkeletonOptions& options = {});

/// The source skeleton at a frame from the registered regions: owned points moved by their
/// region, joint points averaged between parent and child placements.
std::vector<Eigen::Vector3d> skeleton_points(const ModelSkeleton& s, const std::vector<RegionEstimate>& regions);

/// Region motions that carry the rest skeleton onto `points` (retargeted): each region keeps
/// its registered rotation turned by the least rotation aligning its proximal → distal
/// direction, and is placed on its proximal point.
std::vector<model::Pose> region_motions_from_points(const ModelSkeleton& s, const std::vector<RegionEstimate>& regions,
                                                    const std::vector<Eigen::Vector3d>& points);

}  // namespace msk::fusion
