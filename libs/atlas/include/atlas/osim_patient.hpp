#pragma once
/// \file A patient model straight from an OpenSim model (e.g. the gait2392 subject): OpenSim's
/// forward kinematics evaluated at one pose gives the regions' rest poses, the markers' model
/// positions and the joints' centres and axes.
///
/// Conventions (OpenSim 4 / Simbody): a joint places its child by
///   X_ground_child = X_ground_parent * X_parent_F * X_FM(q) * X_child_M^-1,
/// where F and M are the joint frames in parent and child (location/orientation_in_parent and
/// _in_child, body-fixed XYZ angles). For a CustomJoint X_FM = (R, p) with
///   R = R(a1, f1(q)) * R(a2, f2(q)) * R(a3, f3(q))   (rotation1..3; axes in F, i.e. intrinsic),
///   p = f4(q) a4 + f5(q) a5 + f6(q) a6               (translation1..3; expressed in F),
/// as Simbody's FunctionBased mobilizer computes it. The other joint classes are the same
/// with fixed axes: PinJoint (rotation about F's z), WeldJoint (identity), BallJoint and
/// GimbalJoint (X, Y, Z), UniversalJoint (X, Y), FreeJoint (X, Y, Z rotations, then X, Y, Z
/// translations), SliderJoint (translation along x), PlanarJoint (rotation about z,
/// translations along x, y).
///
/// What model::Joint cannot hold (it rotates the child about a fixed centre) is frozen at the
/// pose: a translation that follows a coordinate (the knee's SimmSpline-coupled translations,
/// the ground joint's pelvis_tx/ty/tz) keeps its value at the pose, and a rotation whose
/// function is not q or -q (plus a constant) keeps its angle at the pose. Each frozen degree of
/// freedom is listed in OsimPatient::warnings. Muscles become lines of action
/// (OsimPatientOptions::muscles).
#include <io/osim_model.hpp>
#include <model/patient_model.hpp>

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace msk::atlas {

/// How patient_model_from_osim builds the model.
struct OsimPatientOptions {
  /// The model's subject; empty (default): the .osim model's name (else the file's stem).
  std::string subject = {};
  /// Coordinate values (rad or m, by the coordinate's motion) overriding the coordinates'
  /// default_value; the pose is the rest pose of the model.
  std::map<std::string, double> pose = {};
  /// Load the bodies' meshes as bone parts (in the model frame at the pose, scaled by their
  /// scale_factors; n-gons triangulated by the mesh readers, open meshes kept as they are).
  /// A mesh that cannot be read or is not found is skipped with a warning.
  bool load_meshes = false;
  /// Where the mesh files are; empty (default): the .osim file's folder's `geometry`, then
  /// `Geometry`, then the folder itself (the first that holds the file).
  std::filesystem::path geometry_dir = {};
  /// Convert the muscles: each a muscle of one line of action and no surface (its path points,
  /// conditional points with their ranges, moving points fixed at the pose, wrap objects as
  /// obstacles; a wrap the obstacles cannot hold, a torus, is left out with a warning).
  bool muscles = true;
};

/// A converted model and what the conversion approximated or skipped.
struct OsimPatient {
  model::PatientModel model;
  /// One line per frozen degree of freedom and per skipped mesh, naming joint, coordinate or
  /// file.
  std::vector<std::string> warnings;
};

/// The patient model of the .osim file at `osim` at the pose `options` gives.
/// Regions: one per body (parent: the body its joint hangs from, empty for the ground's child),
/// rest_pose = body frame in ground (the model frame) at the pose, landmarks = the body's markers
/// in the model frame (motion_landmark = true). Joints: one per osim joint, centre = the child
/// joint frame's origin at the pose (m, model frame), coordinates = the rotational coordinates
/// with their axes in the model frame at the pose and rest_value = the coordinate's value at the
/// pose (rad); kind free for the joint from the ground (when it has coordinates), weld without
/// rotations, hinge with one, ball with more.
/// \throws io::IoError, io::ParseError when the file cannot be read or parsed.
/// \throws model::ModelError naming the joint, body or coordinate for an unsupported joint class
///   or function, a reversed (3.x) joint, a body without a joint or a joint cycle, a transform
///   axis driven by several coordinates, or an options.pose coordinate the model lacks.
model::PatientModel patient_model_from_osim(const std::filesystem::path& osim, const OsimPatientOptions& options = {});

/// As patient_model_from_osim, with the warnings. Throws as patient_model_from_osim.
OsimPatient read_osim_patient(const std::filesystem::path& osim, const OsimPatientOptions& options = {});

/// As read_osim_patient on a model already read; `source` names it in the model and in errors,
/// and its folder is where meshes are looked for (as options.geometry_dir says). Throws
/// model::ModelError as patient_model_from_osim.
OsimPatient osim_patient(const io::OsimModel& osim, const std::filesystem::path& source,
                         const OsimPatientOptions& options = {});

/// The value of an OpenSim function at `x` (its scale applied): Constant, LinearFunction,
/// PolynomialFunction (highest order first), SimmSpline (OpenSim's cubic spline: the end
/// third derivatives those of the cubics through the first and last four points, so cubics are
/// reproduced exactly; a parabola for three points, a line for two), NaturalCubicSpline (zero
/// end second derivatives), PiecewiseLinearFunction, PiecewiseConstantFunction (the value of the
/// last knot at or before x). Splines and piecewise-linear functions extrapolate linearly
/// with their end slopes, as OpenSim does.
/// \throws model::ModelError for FunctionType::unsupported, splines whose x and y sizes differ
///   or are empty, or x values that do not increase.
double evaluate_osim_function(const io::osim::Function& f, double x);

/// The coordinate values of `osim` at its default pose with `overrides` applied.
/// \throws model::ModelError for an override naming no coordinate of the model.
std::map<std::string, double> osim_coordinate_values(const io::OsimModel& osim,
                                                     const std::map<std::string, double>& overrides = {});

/// X_FM(q) of joint `joint` (the child joint frame M in the parent joint frame F), see the file
/// comment. `values` holds the coordinates by name (a missing one: its default_value).
/// \throws model::ModelError naming the joint for an unsupported class or function, or an
///   axis driven by more than one coordinate.
model::Pose osim_joint_transform(const io::osim::Joint& joint, const std::map<std::string, double>& values);

/// Every body's frame in the ground frame (the ground too, as identity) at `values`.
/// \throws model::ModelError as osim_joint_transform, for a body without a joint, a joint cycle
///   or a reversed joint.
std::map<std::string, model::Pose> osim_body_poses(const io::OsimModel& osim,
                                                   const std::map<std::string, double>& values);

}  // namespace msk::atlas
