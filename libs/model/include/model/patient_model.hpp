#pragma once
/// \file The patient (or atlas) model every service works against: regions with their
/// landmarks, joints, bone and muscle surfaces, muscles with attachment areas, lines of
/// action and obstacles. Units: metres, radians; rotations as unit quaternions.
#include <geometry/triangle_mesh.hpp>

#include <Eigen/Geometry>

#include <optional>
#include <string>
#include <vector>

namespace msk::model {

/// A rigid transform: x' = rotation * x + translation.
struct Pose {
  Eigen::Quaterniond rotation = Eigen::Quaterniond::Identity();
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();

  /// Applies the pose to a point.
  Eigen::Vector3d operator*(const Eigen::Vector3d& p) const { return rotation * p + translation; }
  /// Composition: (a * b) * x == a * (b * x).
  Pose operator*(const Pose& b) const { return {rotation * b.rotation, rotation * b.translation + translation}; }
  /// The inverse transform.
  Pose inverse() const {
    const Eigen::Quaterniond inv = rotation.conjugate();
    return {inv, -(inv * translation)};
  }
};

/// A named point: an anatomical landmark, or a motion landmark (a marker's model position).
struct Landmark {
  std::string name;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< model frame at rest (m)
  bool motion_landmark = false;
};

/// A rigid body segment.
struct Region {
  std::string name;
  std::string parent;  ///< empty for the root region
  Pose rest_pose;      ///< region frame in the model frame at rest
  std::vector<Landmark> landmarks;
};

enum class JointKind { ball, hinge, free, weld };

/// A generalised coordinate of a joint: a rotation about `axis` (model frame at rest).
struct Coordinate {
  std::string name;
  Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
  double range_min = -3.14159265358979;
  double range_max = 3.14159265358979;
  /// The coordinate's value (rad) in the rest pose: an OpenSim model whose zero pose is not
  /// the imaging pose (LHDL) keeps OpenSim's coordinate values this way.
  double rest_value = 0;
};

struct Joint {
  std::string name;
  JointKind kind = JointKind::ball;
  std::string parent_region;
  std::string child_region;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  ///< rest-pose joint centre, model frame
  std::vector<Coordinate> coordinates;               ///< applied in order (intrinsic)
};

enum class PartKind { bone, muscle, skin, obstacle };

/// A surface of the model in its rest pose.
struct MeshPart {
  std::string name;
  PartKind kind = PartKind::bone;
  std::string region;  ///< region the mesh moves with (for muscles: the origin region)
  geometry::TriangleMesh mesh;
};

enum class ObstacleShape { sphere, cylinder, capped_cylinder, ellipsoid };

/// A wrapping obstacle rigidly attached to a region.
struct Obstacle {
  std::string name;
  std::string region;
  ObstacleShape shape = ObstacleShape::sphere;
  Pose placement;  ///< obstacle frame in the model frame at rest; cylinder axis is local z
  Eigen::Vector3d radii = Eigen::Vector3d::Zero();  ///< sphere r; cylinder r, -, half length; ellipsoid a, b, c
  int quadrant = 0;                                 ///< 0 none, +-1 x, +-2 y, +-3 z: side the path must pass
};

/// A point of a line of action, fixed to a region; conditional when `coordinate` is set.
struct PathPoint {
  std::string region;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< model frame at rest (m)
  std::string coordinate;
  double range_min = 0;
  double range_max = 0;
};

struct LineOfAction {
  std::string name;
  std::vector<PathPoint> points;       ///< origin, via and conditional points, insertion
  std::vector<std::string> obstacles;  ///< obstacle names, in wrapping order
};

enum class FibreTemplate { parallel, pennate, curved, fanned };

struct Muscle {
  std::string name;
  std::string mesh_part;
  std::string origin_region;
  std::string insertion_region;
  std::vector<Landmark> origin_area;     ///< attachment area points on the origin bone
  std::vector<Landmark> insertion_area;  ///< attachment area points on the insertion bone
  std::vector<LineOfAction> lines;
  std::vector<Obstacle> obstacles;
  FibreTemplate fibre_template = FibreTemplate::parallel;
  uint32_t fibre_count = 16;
  uint32_t fibre_segments = 10;
};

/// A whole model of one subject at one revision.
struct PatientModel {
  std::string subject;
  uint32_t revision = 1;
  std::string source;
  std::vector<Region> regions;
  std::vector<Joint> joints;
  std::vector<MeshPart> meshes;
  std::vector<Muscle> muscles;

  /// The named part, or nullptr.
  const Region* find_region(const std::string& name) const;
  const MeshPart* find_mesh(const std::string& name) const;
  const Muscle* find_muscle(const std::string& name) const;
  const Joint* find_joint(const std::string& name) const;
  /// The index of region `name` in `regions` (the solvers work by index per frame), or none.
  std::optional<size_t> region_index(const std::string& name) const;
  /// The index of region `name`. \throws std::invalid_argument "<user>: region <name> is not
  ///   in the model" when it is not.
  size_t required_region_index(const std::string& name, const std::string& user) const;
};

}  // namespace msk::model
