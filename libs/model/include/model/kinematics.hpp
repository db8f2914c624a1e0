#pragma once
/// \file Forward kinematics of the model's joints.
#include <model/patient_model.hpp>

#include <span>

namespace msk::model {

/// A rotation of `angle` radians about the unit `axis`.
Pose rotation_about(const Eigen::Vector3d& axis, double angle, const Eigen::Vector3d& centre);

/// The motion a joint adds to its child: rotations about its coordinate axes, in order,
/// about the joint centre (rest-pose model frame). `q` holds one angle (rad) per coordinate.
/// \throws std::invalid_argument when q.size() differs from the coordinate count.
Pose joint_motion(const Joint& joint, std::span<const double> q);

}  // namespace msk::model
