#pragma once
/// \file An OpenSim model's bodies, joints, coordinates and markers as the kinematics uses
/// them: bodies ordered parents first, each joint's six (or fewer) transform axes with their
/// functions of one coordinate, coordinates by index. Made once from the model as read.
#include <kinematics/function.hpp>

#include <io/osim_model.hpp>

#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace msk::kinematics {

/// One transform axis of a joint: a rotation about, or a translation along, a unit direction
/// of the joint's parent frame, by f(q) of one coordinate (none: f is constant).
struct JointAxis {
  bool rotation = true;
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
  int coordinate = -1;  ///< index into Multibody::coordinates(), -1 when none drives it
  Function function;
};

/// One transform axis of an OpenSim joint as the model writes it: a rotation about or a
/// translation along a unit direction of the joint frame, by `function` of the coordinate
/// named (empty: none drives it; the function is then taken at 0).
struct OsimJointAxis {
  bool rotation = true;
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
  std::string coordinate;
  io::osim::Function function;
};

/// The axes of a joint of any of OpenSim's classes with coordinates (Custom, Pin, Weld, Ball,
/// Gimbal, Universal, Free, Slider, Planar), as a CustomJoint's: rotations first, in order.
/// \throws KinematicsError naming the joint for another class, too few coordinates, an axis
///   driven by several coordinates, an unsupported function class or a zero axis.
std::vector<OsimJointAxis> osim_joint_axes(const io::osim::Joint& joint);

/// A body and the joint that connects it to its parent.
struct MultibodyBody {
  std::string name;
  std::string joint;
  int parent = -1;                                                  ///< index of the parent body; -1: the ground
  Eigen::Isometry3d in_parent = Eigen::Isometry3d::Identity();      ///< joint frame in the parent body
  Eigen::Isometry3d child_inverse = Eigen::Isometry3d::Identity();  ///< the body in its joint frame
  /// Rotations in order (each about its direction after the ones before it), then translations
  /// (along their directions in the joint's parent frame), as OpenSim's CustomJoint applies them.
  std::vector<JointAxis> axes;
};

struct MultibodyCoordinate {
  std::string name;
  io::osim::MotionType motion_type = io::osim::MotionType::rotational;
  double default_value = 0;
  double range_min = 0, range_max = 0;
  bool clamped = false;  ///< kept within its range
  bool locked = false;   ///< held at its default value
  int body = -1;         ///< the body whose joint it belongs to
};

struct MultibodyMarker {
  std::string name;
  int body = -1;
  Eigen::Vector3d location = Eigen::Vector3d::Zero();  ///< m, in the body frame
};

/// An enforced coordinate coupler (OpenSim's CoordinateCouplerConstraint): coordinate
/// `dependent` is scale · f(q[independent]) and is not free.
struct CoordinateCoupling {
  std::string name;
  int dependent = -1;    ///< index into Multibody::coordinates()
  int independent = -1;  ///< index into Multibody::coordinates()
  Function function;
  double scale = 1;
};

class Multibody {
 public:
  /// \throws KinematicsError naming the joint for a joint class, axis or function it cannot
  /// evaluate, a reversed joint, a body no joint connects, a cycle, an axis driven by more than
  /// one coordinate, a marker on a body that is not in the model; an enforced constraint other
  /// than a coordinate coupler of one independent coordinate, or a coupler naming a coordinate
  /// the model lacks, coupling a coordinate twice or to a coupled one.
  explicit Multibody(const io::osim::Model& model);

  const std::vector<MultibodyBody>& bodies() const noexcept { return bodies_; }
  const std::vector<MultibodyCoordinate>& coordinates() const noexcept { return coordinates_; }
  const std::vector<MultibodyMarker>& markers() const noexcept { return markers_; }
  /// The enforced coordinate couplers, in the model's order.
  const std::vector<CoordinateCoupling>& couplings() const noexcept { return couplings_; }
  /// Sets each coupled coordinate of `q` from its independent one. \pre one value per coordinate.
  void apply_couplings(Eigen::VectorXd& q) const;
  /// Whether coordinate `c` is set by a coupler.
  bool is_coupled(int c) const noexcept { return coupling_of_[static_cast<size_t>(c)] >= 0; }
  /// Every coordinate at its default value.
  Eigen::VectorXd default_coordinates() const;
  std::optional<int> coordinate_index(std::string_view name) const;
  std::optional<int> marker_index(std::string_view name) const;
  std::optional<int> body_index(std::string_view name) const;

 private:
  std::vector<MultibodyBody> bodies_;
  std::vector<MultibodyCoordinate> coordinates_;
  std::vector<MultibodyMarker> markers_;
  std::vector<CoordinateCoupling> couplings_;
  std::vector<int> coupling_of_;  // per coordinate: the coupling setting it, -1: none
  void add_couplings(const io::osim::Model& model);
};

}  // namespace msk::kinematics
