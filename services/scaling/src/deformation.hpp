#pragma once
// What each scaling method produces: new vertices for every mesh, and a map for every other
// point of the model (landmarks, path points, obstacles, joint centres) with its Jacobian.
#include "region_field.hpp"
#include "surface_set.hpp"
#include "targets.hpp"

#include <scaling/scaling.hpp>

#include <functional>
#include <map>
#include <vector>

namespace msk::scaling::detail {

struct Deformation {
  std::vector<geometry::VertexMatrix> meshes;  ///< one per atlas mesh, same order
  /// Where a rest point bound to `region` goes.
  std::function<Eigen::Vector3d(const Eigen::Vector3d&, const std::string& region)> point;
  /// The local linear map there (for directions and sizes).
  std::function<Eigen::Matrix3d(const Eigen::Vector3d&, const std::string& region)> jacobian;
  int64_t vertices = 0;
  int64_t constraints = 0;
  double decimation_seconds = 0;
};

/// Per-vertex guide maps: bones (and skins, obstacles) take their region's affine; muscles
/// blend their origin and insertion regions' by inverse squared distance to those bones.
std::vector<Affine> vertex_guides(const SurfaceSet& set, const std::map<std::string, Affine>& fields);

/// seed 000 §3: all surfaces in one sparse least-squares system. `set` holds the atlas's
/// surfaces; the returned point and jacobian maps refer to it and must not outlive it.
Deformation laplacian_deformation(const SurfaceSet& set, const Targets& targets,
                                  const std::map<std::string, Affine>& fields, const ScalingOptions& options);

/// seed 004 §3.2.4: per-region uniform scale from landmark-pair distances.
Deformation marker_pair_deformation(const SurfaceSet& set, const Targets& targets);

/// seed 002: thin-plate splines with a bending penalty per point class.
Deformation tps_deformation(const model::PatientModel& atlas, const Targets& targets,
                            const ThinPlateSplineOptions& options);

}  // namespace msk::scaling::detail
