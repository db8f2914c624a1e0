#pragma once
/// \file Whole-model inverse kinematics as the fusion engine's way of solving a frame
/// (FusionOptions::inverse_kinematics): the OpenSim model the patient model was made from, in
/// its generalised coordinates, and the IK setup whose tasks and weights it uses.
#include <fusion/marker_model.hpp>
#include <io/ik_setup.hpp>
#include <io/mot.hpp>
#include <io/osim_model.hpp>
#include <kinematics/multibody.hpp>
#include <model/patient_model.hpp>

#include <memory>
#include <optional>
#include <string>

namespace msk::fusion {

struct InverseKinematicsModel {
  /// \throws kinematics::KinematicsError as kinematics::Multibody does.
  explicit InverseKinematicsModel(const io::osim::Model& osim, std::optional<io::IkSetup> ik_setup = std::nullopt)
      : multibody(osim), setup(std::move(ik_setup)) {}
  kinematics::Multibody multibody;
  /// Marker weights, coordinate tasks and accuracy; without one every model marker the stream
  /// has weighs 1.
  std::optional<io::IkSetup> setup;
  /// The setup's coordinate_file, read, when a coordinate task takes its values from it: the
  /// task's target at each frame is the file's value at the frame's time (frame index / rate).
  std::optional<io::CoordinateTrial> coordinate_file;
  /// Whether each body's frame at rest is the model frame (a model made by
  /// inverse_kinematics_model_of), so a body's pose is its region's motion; otherwise (an
  /// OpenSim model) a body's frame at rest is its region's rest_pose, and the motion is the
  /// body's pose times rest_pose⁻¹.
  bool bodies_in_model_frame = false;
};

/// Any patient model with joints, for inverse kinematics: each region a body whose frame is the
/// model frame at rest, each joint's coordinates rotations about its axes through its centre
/// (as model::joint_motion turns them, from their rest values), the root region free in the
/// lab (coordinates <root>_rx, _ry, _rz about x, y, z, then <root>_tx, _ty, _tz), and the
/// tracked markers with their weights as the marker tasks.
/// \throws std::invalid_argument naming the joint for more than three coordinates or a region
///   tree without a root; kinematics::KinematicsError as the Multibody does.
InverseKinematicsModel inverse_kinematics_model_of(const model::PatientModel& model, const MarkerModel& markers);

/// The OpenSim model for inverse kinematics, as msk-fusion's --ik-setup / --osim name it:
/// `osim` when not empty, else the setup's model_file (relative to the setup's folder, as
/// OpenSim reads it), with the setup's tasks when `ik_setup` is not empty and its
/// coordinate_file (relative so too) when a task takes values from it. Null when both are
/// empty. \throws io::IoError, io::ParseError naming the file; kinematics::KinematicsError.
std::shared_ptr<const InverseKinematicsModel> load_inverse_kinematics(const std::string& ik_setup,
                                                                      const std::string& osim);

}  // namespace msk::fusion
