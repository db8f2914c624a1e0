#pragma once
// Joint axes of every OpenSim joint class as a CustomJoint's six transform axes (see
// atlas/osim_patient.hpp).
#include <io/osim_model.hpp>
#include <kinematics/multibody.hpp>
#include <model/patient_model.hpp>

#include <map>
#include <string>
#include <vector>

namespace msk::atlas::detail {

/// One transform axis (kinematics::osim_joint_axes).
using OsimAxis = kinematics::OsimJointAxis;

/// The axes of `joint` in application order (rotations first): kinematics::osim_joint_axes.
/// \throws model::ModelError for what that refuses.
std::vector<OsimAxis> joint_axes(const io::osim::Joint& joint);

/// The axis's angle (rad) or displacement (m) at `values`.
/// \throws model::ModelError when the coordinate has no value or the function cannot be evaluated.
double axis_value(const OsimAxis& axis, const std::map<std::string, double>& values, const std::string& joint);

/// A joint frame placed at `location` with body-fixed XYZ `orientation` (rad).
model::Pose joint_frame(const Eigen::Vector3d& location, const Eigen::Vector3d& orientation);

}  // namespace msk::atlas::detail
