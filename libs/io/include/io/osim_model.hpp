#pragma once
/// \file An OpenSim musculoskeletal model as the .osim file describes it (OpenSim 3.x and 4.x
/// layouts read into one representation). Units are OpenSim's: metres, radians, kilograms,
/// newtons. Orientations are body-fixed X-Y-Z Euler angles, as OpenSim stores them. Every point
/// (marker, path point, wrap object, mesh) is expressed in the frame of the Body it belongs to:
/// PhysicalOffsetFrames that points are attached to in 4.x files are folded into the locations.
#include <Eigen/Core>

#include <array>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace msk::io::osim {

using Vec3 = Eigen::Vector3d;

/// The OpenSim Function classes the reader understands.
enum class FunctionType {
  constant,                     ///< Constant: `value`.
  linear_function,              ///< LinearFunction: coefficients = {slope, intercept}.
  polynomial_function,          ///< PolynomialFunction: coefficients, highest order first.
  simm_spline,                  ///< SimmSpline: data points x, y.
  natural_cubic_spline,         ///< NaturalCubicSpline: data points x, y.
  piecewise_linear_function,    ///< PiecewiseLinearFunction: data points x, y.
  piecewise_constant_function,  ///< PiecewiseConstantFunction: data points x, y.
  unsupported,                  ///< Any other class: only `class_name` is kept (not writable).
};

/// A function of one coordinate (a TransformAxis or MovingPathPoint function). A
/// MultiplierFunction wrapping another function is stored as that function with `scale` set
/// (nested multipliers multiply). The function is stored, not evaluated.
struct Function {
  FunctionType type = FunctionType::constant;
  std::string class_name;  ///< The XML class for FunctionType::unsupported, else empty.
  double value = 0.0;      ///< Constant's value.
  std::vector<double> coefficients;
  std::vector<double> x;  ///< Data points of the splines and piecewise functions.
  std::vector<double> y;
  double scale = 1.0;  ///< Product of the enclosing MultiplierFunction scales.
  bool operator==(const Function&) const = default;
};

/// A mesh attached to a Body (3.x DisplayGeometry, 4.x Mesh).
struct Mesh {
  std::string name;                   ///< 3.x meshes are named "<body>_geom_<k>" (k from 1), as OpenSim 4 does.
  std::string mesh_file;              ///< As written, with '\\' normalised to '/'.
  Vec3 scale_factors = Vec3::Ones();  ///< 3.x: VisibleObject scale times DisplayGeometry scale.
  Vec3 orientation = Vec3::Zero();    ///< Mesh frame in the body frame (rad, body-fixed XYZ).
  Vec3 translation = Vec3::Zero();    ///< Mesh frame origin in the body frame (m).
  bool operator==(const Mesh&) const = default;
};

/// The wrap surface classes.
enum class WrapObjectType { wrap_sphere, wrap_cylinder, wrap_ellipsoid, wrap_torus };

/// A wrapping surface fixed to a Body (member of its WrapObjectSet).
struct WrapObject {
  std::string name;
  WrapObjectType type = WrapObjectType::wrap_sphere;
  Vec3 xyz_body_rotation = Vec3::Zero();  ///< rad, body-fixed XYZ.
  Vec3 translation = Vec3::Zero();        ///< m, in the body frame.
  std::string quadrant = "all";           ///< "all", "+x", "-x", "+y", "-y", "+z", "-z".
  bool active = true;
  double radius = 0.0;             ///< WrapSphere, WrapCylinder (m).
  double length = 0.0;             ///< WrapCylinder (m).
  Vec3 dimensions = Vec3::Zero();  ///< WrapEllipsoid semi-axes (m).
  double inner_radius = 0.0;       ///< WrapTorus (m).
  double outer_radius = 0.0;       ///< WrapTorus (m).
  bool operator==(const WrapObject&) const = default;
};

/// A rigid body. inertia is {xx, yy, zz, xy, xz, yz} about the mass centre, in the body frame.
struct Body {
  std::string name;
  double mass = 0.0;                ///< kg
  Vec3 mass_center = Vec3::Zero();  ///< m
  std::array<double, 6> inertia{};  ///< kg m²
  std::vector<Mesh> attached_geometry;
  std::vector<WrapObject> wrap_objects;
  bool operator==(const Body&) const = default;

  /// The symmetric 3×3 inertia matrix built from `inertia`.
  Eigen::Matrix3d inertia_matrix() const;
};

/// How a coordinate moves its joint.
enum class MotionType { rotational, translational, coupled };

/// A generalised coordinate of a joint. Rotational values in rad, translational in m.
/// In 4.x files the motion type is not stored; it is derived from the joint: rotational if the
/// coordinate drives a rotation (a CustomJoint rotation axis, a PinJoint...), else translational.
struct Coordinate {
  std::string name;
  MotionType motion_type = MotionType::rotational;
  double default_value = 0.0;
  std::array<double, 2> range{-10.0, 10.0};
  bool clamped = false;
  bool locked = false;
  bool prescribed = false;
  bool operator==(const Coordinate&) const = default;
};

/// One of the six axes of a CustomJoint's SpatialTransform.
struct TransformAxis {
  std::vector<std::string> coordinates;  ///< Names of the coordinates driving this axis.
  Vec3 axis = Vec3::UnitX();
  Function function;
  bool operator==(const TransformAxis&) const = default;
};

/// A joint between a parent and a child body. The joint frame is placed in the parent at
/// (location_in_parent, orientation_in_parent) and in the child at (location_in_child,
/// orientation_in_child); in 4.x these are the PhysicalOffsetFrames of socket_parent_frame and
/// socket_child_frame (identity when a socket names the body itself).
struct Joint {
  std::string name;
  std::string type = "CustomJoint";  ///< The OpenSim class: CustomJoint, PinJoint, WeldJoint, ...
  std::string parent_body;           ///< Body name, or the ground's name.
  std::string child_body;
  Vec3 location_in_parent = Vec3::Zero();
  Vec3 orientation_in_parent = Vec3::Zero();
  Vec3 location_in_child = Vec3::Zero();
  Vec3 orientation_in_child = Vec3::Zero();
  std::vector<Coordinate> coordinates;
  /// CustomJoint only: rotation1, rotation2, rotation3, translation1, translation2, translation3.
  std::array<TransformAxis, 6> spatial_transform{};
  bool reverse = false;  ///< 3.x `reverse` (kept, not written to 4.x).
  bool operator==(const Joint&) const = default;
};

/// A model marker on a body.
struct Marker {
  std::string name;
  std::string body;
  Vec3 location = Vec3::Zero();  ///< m, in the body frame.
  bool fixed = false;
  bool operator==(const Marker&) const = default;
};

/// The path point classes.
enum class PathPointType { path_point, conditional_path_point, moving_path_point };

/// A point of a muscle's GeometryPath.
struct PathPoint {
  std::string name;
  PathPointType type = PathPointType::path_point;
  std::string body;
  Vec3 location = Vec3::Zero();  ///< m, in the body frame (4.x MovingPathPoints have none: 0).
  /// ConditionalPathPoint: the point is active while `coordinate` is within `range`.
  std::string coordinate;
  std::array<double, 2> range{0.0, 0.0};
  /// MovingPathPoint: x, y, z of the location as functions of these coordinates.
  std::array<std::string, 3> moving_coordinates{};
  std::array<std::optional<Function>, 3> location_functions{};
  bool operator==(const PathPoint&) const = default;
};

/// A wrap object used by a path (PathWrap). range is the 1-based point range it applies to
/// ({-1, -1}: the whole path).
struct PathWrap {
  std::string wrap_object;
  std::string method = "hybrid";  ///< "hybrid", "midpoint" or "axial".
  std::array<int, 2> range{-1, -1};
  bool operator==(const PathWrap&) const = default;
};

/// A muscle (any force class whose name contains "Muscle", and PathActuator).
struct Muscle {
  std::string name;
  std::string type = "Millard2012EquilibriumMuscle";  ///< The OpenSim class as read.
  double max_isometric_force = 1000.0;                ///< N (PathActuator: its optimal_force).
  double optimal_fiber_length = 0.1;                  ///< m
  double tendon_slack_length = 0.2;                   ///< m
  double pennation_angle_at_optimal = 0.0;            ///< rad
  std::vector<PathPoint> path_points;                 ///< GeometryPath / PathPointSet, in path order.
  std::vector<PathWrap> path_wraps;                   ///< GeometryPath / PathWrapSet.
  bool operator==(const Muscle&) const = default;
};

/// A whole model. The ground is kept apart from the bodies (3.x: the jointless "ground" Body).
/// A constraint of the model's ConstraintSet. A CoordinateCouplerConstraint makes the
/// dependent coordinate scale_factor · f(independent coordinates); another class is kept by
/// name and class only.
struct Constraint {
  std::string name;
  std::string class_name;                            ///< e.g. CoordinateCouplerConstraint, WeldConstraint
  bool enforced = true;                              ///< 4.x isEnforced, 3.x not isDisabled
  std::vector<std::string> independent_coordinates;  ///< a coupler's
  std::string dependent_coordinate;                  ///< a coupler's
  Function function;                                 ///< a coupler's coupled_coordinates_function
  double scale_factor = 1.0;
  bool operator==(const Constraint&) const = default;
};

struct Model {
  std::string name;
  int document_version = 40000;  ///< OpenSimDocument Version as read (30000, 40000...).
  std::string credits;           ///< UTF-8 (Latin-1 bytes of the file transcoded).
  std::string publications;
  Vec3 gravity{0.0, -9.80665, 0.0};  ///< m/s²
  Body ground{.name = "ground"};
  std::vector<Body> bodies;
  std::vector<Joint> joints;
  std::vector<Marker> markers;
  std::vector<Muscle> muscles;
  std::vector<Constraint> constraints;  ///< the ConstraintSet, in file order
  bool operator==(const Model&) const = default;

  /// The body named `name` (the ground too), or nullptr.
  const Body* find_body(std::string_view name) const;
  /// The joint named `name`, or nullptr.
  const Joint* find_joint(std::string_view name) const;
  /// The joint whose child is body `name`, or nullptr.
  const Joint* joint_of_child(std::string_view body) const;
  /// The coordinate named `name` in any joint, or nullptr.
  const Coordinate* find_coordinate(std::string_view name) const;
  /// The joint owning coordinate `name`, or nullptr.
  const Joint* joint_of_coordinate(std::string_view name) const;
  /// The marker named `name`, or nullptr.
  const Marker* find_marker(std::string_view name) const;
  /// The muscle named `name`, or nullptr.
  const Muscle* find_muscle(std::string_view name) const;
  /// The wrap object named `name` on any body (the ground too), or nullptr.
  const WrapObject* find_wrap_object(std::string_view name) const;
  /// Number of coordinates over all joints.
  std::size_t coordinate_count() const;
};

}  // namespace msk::io::osim

namespace msk::io::osim {

/// The rotation of OpenSim's body-fixed X-Y-Z Euler angles (rad): Rx(a) * Ry(b) * Rz(c).
Eigen::Matrix3d rotation_xyz(const Vec3& angles);

}  // namespace msk::io::osim

namespace msk::io {
/// The OpenSim model type (msk::io::osim::Model).
using OsimModel = osim::Model;
}  // namespace msk::io
