#pragma once
/// \file The peer of the deformation benchmark: CGAL's Surface_mesh_deformation (as-rigid-as-
/// possible, Sorkine & Alexa) on a muscle surface whose handles are the vertices our deformer
/// attaches to the bones, moved rigidly with them frame by frame; the region of interest is
/// the whole surface. Kept in its own translation unit (CGAL-heavy).
#include <geometry/triangle_mesh.hpp>

#include <Eigen/Core>

#include <vector>

namespace bench {

/// What the peer measured over a sweep.
struct ArapFigures {
  double preprocess_ms = 0;  ///< building the mesh, the ROI and the factorisation
  double ms_per_frame = 0;   ///< mean wall time of one frame's deform() (all iterations)
  double median_ms_per_frame = 0;
  double max_volume_error_percent = 0;  ///< |V − V_rest| / V_rest over the frames
  int frames = 0;
  int iterations = 0;  ///< ARAP iterations per frame
};

/// Runs ARAP on `rest` with handle vertices `handles` set, frame by frame, to
/// `targets[frame][k]` (positions of handles[k], m), `iterations` local/global iterations per
/// frame, each frame starting from the previous frame's result.
/// \throws std::invalid_argument when a target list's size differs from the handle count.
/// \throws std::runtime_error when CGAL's preprocessing fails.
ArapFigures run_arap_peer(const msk::geometry::TriangleMesh& rest, const std::vector<Eigen::Index>& handles,
                          const std::vector<std::vector<Eigen::Vector3d>>& targets, int iterations);

}  // namespace bench
