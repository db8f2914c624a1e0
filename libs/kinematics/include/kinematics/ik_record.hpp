#pragma once
/// \file The frames of an inverse kinematics run as the two tables OpenSim's IK tool writes:
/// the motion (every coordinate of the model, in its order, under its name; write it with
/// io::MotWriteOptions::in_degrees for OpenSim's degrees) and the marker errors
/// (`_ik_marker_errors.sto`: total_squared_error, marker_error_RMS, marker_error_max).
#include <kinematics/inverse.hpp>
#include <kinematics/multibody.hpp>

#include <io/mot.hpp>

#include <vector>

namespace msk::kinematics {

class IkRecord {
 public:
  /// `multibody` must outlive the record.
  explicit IkRecord(const Multibody& multibody) : multibody_(multibody) {}

  /// Appends one solved frame at `time_s`. \pre frame.q has one value per coordinate.
  void add(double time_s, const InverseKinematicsFrame& frame);
  size_t frames() const noexcept { return times_.size(); }

  /// Every coordinate per frame (rad, m), the translations flagged, named "Coordinates".
  io::CoordinateTrial motion() const;
  /// Per frame: total_squared_error (m²), marker_error_RMS and marker_error_max (m).
  io::CoordinateTrial marker_errors() const;

 private:
  const Multibody& multibody_;
  std::vector<double> times_;
  std::vector<Eigen::VectorXd> q_;
  std::vector<std::array<double, 3>> errors_;
};

}  // namespace msk::kinematics
