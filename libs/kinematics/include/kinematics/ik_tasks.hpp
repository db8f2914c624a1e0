#pragma once
/// \file The tasks of an inverse kinematics solve, taken as OpenSim's IK tool takes them from
/// its setup: the applied marker tasks whose marker is both in the model and in the trial,
/// each with its weight, and the applied coordinate tasks with their targets.
#include <kinematics/inverse.hpp>
#include <kinematics/multibody.hpp>

#include <io/ik_setup.hpp>

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace msk::kinematics {

struct IkTaskSet {
  std::vector<MarkerTask> markers;
  std::vector<size_t> trial_marker;  ///< per marker task, its column in the trial
  std::vector<CoordinateTask> coordinates;
  std::vector<std::string> left_out;  ///< marker tasks not applied, or whose marker the model or the trial lacks
};

/// The tasks of `setup` on `multibody` for a trial with markers `trial_markers`; without a
/// setup (nullptr), every model marker the trial has, at weight 1, and no coordinate task.
/// default_value coordinate tasks aim at the model's default, manual_value ones at their value.
/// \throws KinematicsError for a coordinate task naming no coordinate of the model, or asking
/// for values from a file (from_file is not read).
IkTaskSet ik_tasks(const Multibody& multibody, const io::IkSetup* setup, std::span<const std::string> trial_markers);

}  // namespace msk::kinematics
