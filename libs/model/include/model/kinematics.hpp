#pragma once
/// \file Forward kinematics of the model's joints.
#include <model/patient_model.hpp>

#include <map>
#include <span>
#include <string>
#include <vector>

namespace msk::model {

/// A rotation of `angle` radians about the unit `axis`.
Pose rotation_about(const Eigen::Vector3d& axis, double angle, const Eigen::Vector3d& centre);

/// The motion a joint adds to its child relative to the rest pose: R(q) R(q_rest)^-1 about
/// the joint centre (rest-pose model frame), where R(q) is the rotations about the joint's
/// coordinate axes in order (intrinsic, as OpenSim's CustomJoint) and q_rest the coordinates'
/// rest values. `q` holds one angle (rad) per coordinate.
/// \throws std::invalid_argument when q.size() differs from the coordinate count.
Pose joint_motion(const Joint& joint, std::span<const double> q);

/// The unit axis coordinate `k` of `joint` turns about at `q`, in the parent's rest frame:
/// R1(q1) … R(k−1)(q(k−1)) a_k (the rotations before it applied to its own axis), through the
/// joint centre. \pre k < q.size() == the coordinate count.
Eigen::Vector3d coordinate_axis(const Joint& joint, std::span<const double> q, size_t k);

/// Whole-model forward kinematics: the motion (rest-pose model frame -> current model frame)
/// of every region, in `model.regions` order, for the coordinate values `coordinates`
/// (coordinate name -> value in rad; a coordinate of the model missing from the map takes its
/// rest_value, names the model does not have are ignored).
///
/// A root region (empty parent) does not move: its motion is the identity, and a joint whose
/// child is a root region (e.g. a free joint to the ground) is ignored with its coordinates.
/// Any other region moves as parent motion * joint_motion(joint, q) with the joint whose
/// child_region is the region; a region without such a joint, or with a weld joint, moves
/// rigidly with its parent. Parents may come in any order in `model.regions`.
/// 	hrows ModelError naming the region when a parent is not a region of the model, the
///   parent chain has a cycle, or the region's joint names another parent region; naming the
///   coordinate when its value (given or rest) is not finite.
std::vector<Pose> region_motions(const PatientModel& model, const std::map<std::string, double>& coordinates);

}  // namespace msk::model
