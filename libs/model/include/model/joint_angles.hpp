#pragma once
/// \file Joint coordinates from region poses: the inverse of model::joint_motion.
#include <model/patient_model.hpp>

#include <map>
#include <span>
#include <string>
#include <vector>

namespace msk::model {

/// The coordinates q (rad, one per joint coordinate) whose joint motion R(q) R(q_rest)^-1
/// best matches the rotation of `relative_motion` (the child's motion relative to its
/// parent: parent_motion^-1 * child_motion). Solved by Gauss–Newton on the rotation error
/// from `initial` (the previous frame's values; empty: the rest values), so curves stay
/// continuous across ±π. With fewer than three coordinates the best fit in the least-squares
/// sense of the rotation vector is returned.
/// \throws std::invalid_argument when `initial` is non-empty and not one value per coordinate.
std::vector<double> joint_coordinates(const Joint& joint, const Pose& relative_motion,
                                      std::span<const double> initial = {});

/// The angle (rad) between the rotation of `relative_motion` and the joint motion at `q`.
double joint_rotation_error(const Joint& joint, const Pose& relative_motion, std::span<const double> q);

/// Every coordinate's value (rad) in the pose given by `region_motions` (one motion per model
/// region, in model order): each joint between two regions is inverted from the child's
/// motion relative to its parent, starting from `previous` (coordinate name → value, e.g. the
/// last frame's) or the rest values. Coordinates of joints to the ground are left out.
/// \throws std::invalid_argument when region_motions does not have one pose per region, or
///   ModelError when a joint names a region that is not in the model.
std::map<std::string, double> coordinate_values(const PatientModel& model, const std::vector<Pose>& region_motions,
                                                const std::map<std::string, double>& previous = {});

}  // namespace msk::model
