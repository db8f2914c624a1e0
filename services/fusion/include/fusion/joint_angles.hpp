#pragma once
/// \file Joint coordinates from region poses: the inverse of model::joint_motion.
#include <model/patient_model.hpp>

#include <span>
#include <vector>

namespace msk::fusion {

/// The coordinates q (rad, one per joint coordinate) whose joint motion R(q) R(q_rest)^-1
/// best matches the rotation of `relative_motion` (the child's motion relative to its
/// parent: parent_motion^-1 * child_motion). Solved by Gauss–Newton on the rotation error
/// from `initial` (the previous frame's values; empty: the rest values), so curves stay
/// continuous across ±π. With fewer than three coordinates the best fit in the least-squares
/// sense of the rotation vector is returned.
/// \throws std::invalid_argument when `initial` is non-empty and not one value per coordinate.
std::vector<double> joint_coordinates(const model::Joint& joint, const model::Pose& relative_motion,
                                      std::span<const double> initial = {});

/// The angle (rad) between the rotation of `relative_motion` and the joint motion at `q`.
double joint_rotation_error(const model::Joint& joint, const model::Pose& relative_motion, std::span<const double> q);

}  // namespace msk::fusion
