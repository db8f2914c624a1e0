#pragma once
// What the resolver takes from an OpenSim model: body frames in the model (mesh) frame,
// joints with rest values, markers, muscle paths and wrap objects as model parts.
#include <io/osim.hpp>
#include <model/patient_model.hpp>

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace msk::atlas::detail {

/// The pose of every .osim body frame in the model frame. A body's frame is found from its
/// first attached mesh: the atlas meshes are the same surfaces in the mesh-file frame, so the
/// body frame is the inverse of the mesh's placement. A body without a mesh (and the ground)
/// coincides with the model frame.
class OsimFrames {
 public:
  /// \throws model::ModelError when a mesh's scale factors differ from `mesh_unit_m` (the
  ///   atlas meshes would not be the .osim's surfaces at the same size).
  OsimFrames(const io::OsimModel& osim, double mesh_unit_m);
  /// Given body frames (body name → body frame in the model frame), e.g. OpenSim's forward
  /// kinematics at a pose (atlas/osim_patient.hpp).
  explicit OsimFrames(std::map<std::string, model::Pose> body_to_model) : frames_(std::move(body_to_model)) {}

  /// Body frame → model frame. \throws model::ModelError for an unknown body.
  const model::Pose& body_to_model(const std::string& body) const;
  /// A point given in a body frame, in the model frame (m).
  Eigen::Vector3d point(const std::string& body, const Eigen::Vector3d& location) const;

 private:
  std::map<std::string, model::Pose> frames_;
};

/// The markers on `body`, in the model frame. \throws model::ModelError for an unknown body.
std::vector<model::Landmark> osim_markers(const io::OsimModel& osim, const OsimFrames& frames, const std::string& body);

/// The joint named `name` as a model joint between its bodies' regions: coordinate axes in
/// the model frame, rest values solving "the rest pose is the mesh pose", centre at the
/// joint frame's origin in the parent.
/// \throws model::ModelError for an unknown joint, joint frames whose origins do not
///   coincide at rest, translating or non-linear coordinates, or a rest pose no coordinate
///   values reach.
model::Joint osim_joint(const io::OsimModel& osim, const OsimFrames& frames, const std::string& name);

/// Muscle `name`'s geometry path as a line of action (obstacles named by its path wraps).
/// \throws model::ModelError for an unknown muscle or a MovingPathPoint.
model::LineOfAction osim_line(const io::OsimModel& osim, const OsimFrames& frames, const std::string& name);

/// The wrap objects muscle `name`'s path uses, as obstacles on their bodies' regions.
/// \throws model::ModelError for a WrapTorus (no obstacle shape holds it).
/// The obstacles of wrap object `wrap_object` (every body's of that name) used by `muscle`.
/// \throws model::ModelError naming muscle and object when no body has it, or it is a torus.
std::vector<model::Obstacle> osim_wrap_obstacles(const io::OsimModel& osim, const OsimFrames& frames,
                                                 const std::string& muscle, const std::string& wrap_object);

/// Every muscle of `osim` with at least two path points as a muscle of lines of action only (no
/// mesh part): origin and insertion regions the first and last points' bodies, one line of its
/// name; moving path points fixed where `values` (every coordinate at the pose) put them and
/// wrap objects that cannot be obstacles left out, each said in `warnings`.
/// \throws model::ModelError for a moving point whose coordinate the model lacks, or an
///   unsupported location function.
std::vector<model::Muscle> osim_line_muscles(const io::OsimModel& osim, const OsimFrames& frames,
                                             const std::map<std::string, double>& values,
                                             std::vector<std::string>& warnings);

std::vector<model::Obstacle> osim_obstacles(const io::OsimModel& osim, const OsimFrames& frames,
                                            const std::string& name);

}  // namespace msk::atlas::detail
