#pragma once
/// \file Whole-model inverse kinematics as the fusion engine's way of solving a frame
/// (FusionOptions::inverse_kinematics): the OpenSim model the patient model was made from, in
/// its generalised coordinates, and the IK setup whose tasks and weights it uses.
#include <io/ik_setup.hpp>
#include <io/osim_model.hpp>
#include <kinematics/multibody.hpp>

#include <optional>

namespace msk::fusion {

struct InverseKinematicsModel {
  /// \throws kinematics::KinematicsError as kinematics::Multibody does.
  explicit InverseKinematicsModel(const io::osim::Model& osim, std::optional<io::IkSetup> ik_setup = std::nullopt)
      : multibody(osim), setup(std::move(ik_setup)) {}
  kinematics::Multibody multibody;
  /// Marker weights, coordinate tasks and accuracy; without one every model marker the stream
  /// has weighs 1.
  std::optional<io::IkSetup> setup;
};

}  // namespace msk::fusion
