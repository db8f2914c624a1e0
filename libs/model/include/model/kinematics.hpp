#pragma once
/// \file Forward kinematics of the model's joints.
#include <model/patient_model.hpp>

#include <span>

namespace msk::model {

/// A rotation of `angle` radians about the unit `axis`.
Pose rotation_about(const Eigen::Vector3d& axis, double angle, const Eigen::Vector3d& centre);

/// The motion a joint adds to its child relative to the rest pose: R(q) R(q_rest)^-1 about
/// the joint centre (rest-pose model frame), where R(q) is the rotations about the joint's
/// coordinate axes in order (intrinsic, as OpenSim's CustomJoint) and q_rest the coordinates'
/// rest values. `q` holds one angle (rad) per coordinate.
/// \throws std::invalid_argument when q.size() differs from the coordinate count.
Pose joint_motion(const Joint& joint, std::span<const double> q);

}  // namespace msk::model
