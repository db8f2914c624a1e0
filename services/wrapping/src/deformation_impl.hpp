#pragma once
// The state of a MuscleDeformer, shared by its construction (deformation.cpp) and its
// per-frame solve (deformation_frame.cpp).
#include "deformation_internal.hpp"
#include <geometry/distance_grid.hpp>
#include <geometry/sparse_ldlt.hpp>

#include <wrapping/deformation.hpp>

#include <Eigen/SparseCore>

#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <vector>

namespace msk::wrapping {

namespace detail {
/// \throws std::invalid_argument naming `what` when the pose is not finite or not unit.
void check_pose(const model::Pose& p, const char* what);
/// resample_polyline with the error prefixed by `where` and the line index.
std::vector<Eigen::Vector3d> resampled(const std::vector<Eigen::Vector3d>& line, int n, size_t index,
                                       const char* where);
/// What is known of each vertex's signed distance from one bone: at `point` (bone rest frame)
/// it was at least `value` (> 0 outside; ≤ 0 inside or unknown). The distance is
/// 1-Lipschitz, so a vertex now nearer than `value` to that point is outside without a query.
struct BoneMemory {
  const geometry::AabbTree* tree = nullptr;
  std::unique_ptr<geometry::DistanceGrid> grid;  ///< of a bone kept from frame to frame, or none
  std::vector<Eigen::Vector3d> point;
  std::vector<double> value;
  std::vector<Eigen::Index> triangle;  ///< the nearest bone triangle last found, or -1: where the next search starts
};
}  // namespace detail

using geometry::VertexMatrix;

struct MuscleDeformer::Impl {
  DeformationOptions options;
  geometry::TriangleMatrix triangles;
  VertexMatrix rest;
  double rest_volume = 0;
  std::vector<detail::FramedLine> lines;
  std::vector<int> line_of;  ///< per vertex: bound line
  std::vector<double> u;     ///< per vertex: arc-length fraction on it
  std::vector<Eigen::Matrix3d> rest_frame_transposed;  ///< per vertex: its line's frame at u, transposed
  std::vector<Eigen::Vector3d> rest_tangent;           ///< per vertex: that frame's first column
  std::vector<Eigen::Vector3d> offset;                 ///< in the rest frame's coordinates
  std::vector<int> attachment;          ///< -1 free, 0 origin, 1 insertion
  std::vector<int> near_bone;           ///< per vertex: nearer attachment bone (0, 1)
  std::vector<double> bone_blend;       ///< per free vertex: weight of that bone's motion
  std::vector<std::array<Eigen::Index, 2>> edges;
  std::vector<Eigen::Vector3d> edge_vector;  ///< per edge {a, b}: rest a − rest b
  std::vector<Eigen::Vector3d> rest_normals;
  std::optional<geometry::SparseLdlt> system;  ///< the energy's matrix, factorised once

  std::vector<std::vector<Eigen::Index>> neighbours;  ///< one-ring per vertex
  /// The triangles around each vertex, compressed: vertex v's at [fan_start[v], fan_start[v+1]).
  std::vector<int32_t> fan_start, fan;

  /// The soft push-out constraints of a frame: vertices and their targets outside the bones.
  struct PushOut {
    std::vector<Eigen::Index> vertex;
    std::vector<Eigen::Vector3d> target;
    std::vector<int> slot;  ///< per mesh vertex: index into vertex/target, or -1
  };

  /// Re-solves the energy with the push-out constraints added, over the pushed vertices and
  /// those within options.collision_rings rings of them (attachments excluded); every other
  /// vertex is held where x has it. A small sparse system factorised per call: the influence
  /// of a constraint decays within a few rings, and the pushed regions are a small part of
  /// the surface. `rhs` is the full system's right-hand side of the frame.
  void solve_local(VertexMatrix& x, const VertexMatrix& rhs, const PushOut& push) const;

  Eigen::Index n() const { return rest.rows(); }

  /// A frame's guidance: per triangle its rest normal turned by the rotations of its corners'
  /// local maps (summed, not normalised), the attachment targets (zero rows for free vertices),
  /// the system's right-hand side and, when asked for, the volume's gradient at the guidance
  /// positions (zero at attachments; else empty), whose image under the system's inverse can
  /// be the first volume search's direction, solved with the right-hand side in one sweep.
  struct Guidance {
    std::vector<Eigen::Vector3d> guided_normal;
    VertexMatrix target;
    VertexMatrix rhs;
    VertexMatrix volume_gradient;
  };
  /// The guidance of the current lines (resampled, framed with the bones' twist) and bone
  /// motions. \throws std::invalid_argument for a degenerate or non-finite line.
  Guidance guidance(const std::vector<std::vector<Eigen::Vector3d>>& current_lines, const model::Pose& origin_motion,
                    const model::Pose& insertion_motion, bool with_volume_gradient) const;

  /// Fills near_bone and bone_blend of the free vertices: the bone of the nearest attached
  /// vertex and a smoothstep weight from 1 there to 0 at options.attachment_band_m.
  void blend_band();

  /// The triangles whose normal turned more than 90° from their guided normal.
  std::vector<Eigen::Index> inverted(const VertexMatrix& x, const std::vector<Eigen::Vector3d>& guided_normal) const;

  /// Moves the listed vertices of x that are inside a bone back out of it.
  using KeepOut = std::function<void(VertexMatrix& x, const std::vector<Eigen::Index>& vertices)>;

  /// Up to options.untangle_iterations umbrella steps on the free vertices around inverted
  /// triangles, each followed by keep_out (when set) on the moved vertices; returns whether
  /// any vertex moved. `folded_now`, when not empty, is inverted(x, guided_normal), already known.
  bool untangle(VertexMatrix& x, const std::vector<Eigen::Vector3d>& guided_normal, const KeepOut& keep_out,
                std::vector<Eigen::Index> folded_now = {}) const;

  /// The last frame's memory, reused by the next frame whose call gets the lock (a concurrent
  /// call works from the rest clearances instead; the results are the same either way).
  mutable std::mutex memory_mutex;
  mutable std::vector<detail::BoneMemory> memory;

  /// What restore_volume did: the line searches taken and the volume of the result (m³).
  struct VolumeRestored {
    int searches = 0;
    double volume_m3 = 0;
  };
  /// Moves x along M⁻¹∂V/∂x (zero at attachments and at pushed-out vertices) to the rest
  /// volume (deformation_restore.cpp); the first search along `first` instead when given
  /// (zero at the held vertices).
  VolumeRestored restore_volume(VertexMatrix& x, const PushOut* push, const VertexMatrix* first = nullptr) const;
};

}  // namespace msk::wrapping
