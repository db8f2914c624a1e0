#pragma once
// Joint axes of every OpenSim joint class as a CustomJoint's six transform axes (see
// atlas/osim_patient.hpp).
#include <io/osim_model.hpp>
#include <model/patient_model.hpp>

#include <map>
#include <string>
#include <vector>

namespace msk::atlas::detail {

/// One transform axis: a rotation about or a translation along `axis` (unit, joint frame F)
/// by function(coordinate value); an empty coordinate means a constant function of 0.
struct OsimAxis {
  bool rotation = true;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();
  std::string coordinate;
  io::osim::Function function;
};

/// The axes of `joint` in application order (rotations first).
/// \throws model::ModelError for an unsupported class, too few coordinates, an axis driven by
///   several coordinates, an unsupported function or a zero axis.
std::vector<OsimAxis> joint_axes(const io::osim::Joint& joint);

/// The axis's angle (rad) or displacement (m) at `values`.
/// \throws model::ModelError when the coordinate has no value or the function cannot be evaluated.
double axis_value(const OsimAxis& axis, const std::map<std::string, double>& values, const std::string& joint);

/// A joint frame placed at `location` with body-fixed XYZ `orientation` (rad).
model::Pose joint_frame(const Eigen::Vector3d& location, const Eigen::Vector3d& orientation);

}  // namespace msk::atlas::detail
