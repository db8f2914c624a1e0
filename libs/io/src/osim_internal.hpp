#pragma once
// Private interface between the .osim reader's translation units (osim_*.cpp).
#include <io/osim_model.hpp>

#include "model_xml.hpp"

#include <Eigen/Geometry>

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace msk::io::osim::detail {

using model_xml::Reader;
using tinyxml2::XMLElement;

// ---- rotations (osim_frames.cpp) ----
/// Body-fixed X-Y-Z Euler angles of `r`.
Vec3 euler_xyz(const Eigen::Matrix3d& r);
/// The transform of an (orientation, translation) pair.
Eigen::Isometry3d make_transform(const Vec3& orientation, const Vec3& translation);
/// True when `t` is the identity to round-off.
bool is_identity(const Eigen::Isometry3d& t);

/// Where a frame sits: the body it is fixed to and its transform in that body's frame.
/// orientation and translation are the exact file values when the frame is offset directly
/// from the body (else they are recovered from in_body).
struct Placement {
  std::string body;
  Eigen::Isometry3d in_body = Eigen::Isometry3d::Identity();
  Vec3 orientation = Vec3::Zero();
  Vec3 translation = Vec3::Zero();
};

/// A PhysicalOffsetFrame as declared (4.x).
struct OffsetFrame {
  std::string name;
  std::string owner_joint;    ///< Joint whose <frames> list holds it, or "".
  std::string owner_body;     ///< Body whose <components> list holds it, or "".
  std::string socket_parent;  ///< Path of the frame it is offset from.
  Vec3 translation = Vec3::Zero();
  Vec3 orientation = Vec3::Zero();
  const XMLElement* element = nullptr;
};

/// Resolves 4.x socket paths ("/bodyset/femur_r", "/ground", "pelvis_offset",
/// "/jointset/hip_r/pelvis_offset", "..") to a body and a transform.
class FrameTable {
 public:
  FrameTable(const Reader& reader, std::string ground, std::vector<std::string> bodies)
      : reader_(reader), ground_(std::move(ground)), bodies_(std::move(bodies)) {}
  void add(OffsetFrame frame) { frames_.push_back(std::move(frame)); }
  /// Resolves `path` as seen from joint `joint` (or "") and body `body` (or ""); throws
  /// ParseError at `at` when it names nothing known.
  Placement resolve(std::string_view path, std::string_view joint, std::string_view body, const XMLElement& at) const;

 private:
  Placement resolve_depth(std::string_view path, std::string_view joint, std::string_view body, const XMLElement& at,
                          int depth) const;
  /// What a path names: an offset frame, or (frame null) the body or ground `body` ("" when nothing).
  struct Target {
    const OffsetFrame* frame = nullptr;
    std::string body;
  };
  Target lookup(const std::vector<std::string_view>& parts, std::string_view joint, std::string_view body) const;
  const OffsetFrame* find_frame(std::string_view name, std::string_view joint, std::string_view body) const;
  bool is_body(std::string_view name) const;

  const Reader& reader_;
  std::string ground_;
  std::vector<std::string> bodies_;
  std::vector<OffsetFrame> frames_;
};

/// Reads a PhysicalOffsetFrame element.
OffsetFrame read_offset_frame(const Reader& reader, const XMLElement& e);

// ---- functions (osim_function.cpp) ----
/// True when `tag` names a Function class (known or not: any "*Function" or "*Spline", Constant).
bool is_function_class(std::string_view tag);
/// The function held by property `property` of `owner`: either a child element named
/// `property` wrapping the function class element (3.x "<function><LinearFunction>", 4.x
/// "<x_location><SimmSpline>"), or a function class element with name="<property>" (4.x
/// "<LinearFunction name=\"function\">"). nullopt when there is none.
std::optional<Function> find_function(const Reader& reader, const XMLElement& owner, const char* property);
/// Reads a function class element (e.g. <SimmSpline>).
Function read_function(const Reader& reader, const XMLElement& e);

// ---- constraints (osim_constraint.cpp) ----
/// The model's ConstraintSet (3.x and 4.x spell it alike); a coupler without a dependent or an
/// independent coordinate or a function is an error at its element.
std::vector<Constraint> read_constraints(const Reader& reader, const XMLElement& model);

// ---- bodies (osim_body.cpp) ----
/// Mass, mass centre and inertia of a Body (3.x inertia_xx... or 4.x inertia).
void read_body_inertial(const Reader& reader, const XMLElement& e, Body& body);
/// The WrapObjectSet of a Body or Ground element.
std::vector<WrapObject> read_wrap_objects(const Reader& reader, const XMLElement& e);
/// 3.x meshes of a Body: VisibleObject / GeometrySet / DisplayGeometry (or geometry_files).
std::vector<Mesh> read_meshes_3x(const Reader& reader, const XMLElement& body_element, const std::string& body);
/// Appends the 4.x <Mesh> elements of the <attached_geometry> of `owner` (a Body, Ground or
/// PhysicalOffsetFrame element named `owner_name`, placed in its body by `at`) to `out`.
/// A Mesh's socket_frame must name its owner ("..", or a path ending in the owner's name).
void read_meshes_4x(const Reader& reader, const XMLElement& owner, const std::string& owner_name, const Placement& at,
                    std::vector<Mesh>& out);

// ---- joints (osim_joint.cpp) ----
/// The six axes of a CustomJoint's <SpatialTransform>.
std::array<TransformAxis, 6> read_spatial_transform(const Reader& reader, const XMLElement& joint);
/// A 3.x joint nested in the child body `child` (the element inside <Joint>).
Joint read_joint_3x(const Reader& reader, const XMLElement& e, const std::string& child);
/// A 4.x joint of the JointSet; its frames are added to `frames` before the sockets resolve.
Joint read_joint_4x(const Reader& reader, const XMLElement& e, FrameTable& frames);

// ---- forces and markers (osim_force.cpp) ----
/// Resolves the frame a point element is attached to: its body and the point frame in it.
using AttachmentResolver = std::function<Placement(const XMLElement& point)>;
/// Resolves a coordinate reference (3.x name, 4.x socket path) to a coordinate name.
using CoordinateResolver = std::function<std::string(const XMLElement& at, const std::string& reference)>;
/// The muscles of a ForceSet element (other forces are skipped). `model` (bodies read) checks
/// that path wraps name existing wrap objects.
std::vector<Muscle> read_muscles(const Reader& reader, const XMLElement& force_set, const Model& model,
                                 const AttachmentResolver& attach, const CoordinateResolver& coordinate);
/// The markers of a MarkerSet element.
std::vector<Marker> read_markers(const Reader& reader, const XMLElement& marker_set, const AttachmentResolver& attach);

/// The element children of `<set><objects>` (empty when absent).
std::vector<const XMLElement*> set_objects(const XMLElement* set);
/// The last component of a socket path ("/jointset/knee_r/knee_angle_r" → "knee_angle_r").
std::string_view path_leaf(std::string_view path);

}  // namespace msk::io::osim::detail
