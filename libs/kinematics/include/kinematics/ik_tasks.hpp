#pragma once
/// \file The tasks of an inverse kinematics solve, taken as OpenSim's IK tool takes them from
/// its setup: the applied marker tasks whose marker is both in the model and in the trial,
/// each with its weight, and the applied coordinate tasks with their targets.
#include <kinematics/inverse.hpp>
#include <kinematics/multibody.hpp>

#include <io/ik_setup.hpp>
#include <io/mot.hpp>

#include <cstddef>
#include <span>
#include <string>
#include <vector>

namespace msk::kinematics {

struct IkTaskSet {
  std::vector<MarkerTask> markers;
  std::vector<size_t> trial_marker;  ///< per marker task, its column in the trial
  std::vector<CoordinateTask> coordinates;
  /// Per coordinate task: its column in the coordinate file when its values come from there
  /// (from_file; the target changes per frame, coordinate_file_value), else -1.
  std::vector<Eigen::Index> file_column;
  std::vector<std::string> left_out;  ///< marker tasks not applied, or whose marker the model or the trial lacks
};

/// The tasks of `setup` on `multibody` for a trial with markers `trial_markers`; without a
/// setup (nullptr), every model marker the trial has, at weight 1, and no coordinate task.
/// default_value coordinate tasks aim at the model's default, manual_value ones at their value,
/// from_file ones at the column of `coordinate_file` (the setup's, read; its first row's value
/// until coordinate_file_value sets a frame's).
/// \throws KinematicsError for a coordinate task naming no coordinate of the model, or taking
/// its values from a coordinate file that is not given or has no column of that name.
IkTaskSet ik_tasks(const Multibody& multibody, const io::IkSetup* setup, std::span<const std::string> trial_markers,
                   const io::CoordinateTrial* coordinate_file = nullptr);

/// Column `column` of `file` at `time_s` (rad or m), interpolated linearly between its rows
/// and held at the first and last. \pre the column exists and the file has a row.
double coordinate_file_value(const io::CoordinateTrial& file, Eigen::Index column, double time_s);

}  // namespace msk::kinematics
