#pragma once
/// \file Volume-preserving gradient-domain deformation of a muscle surface driven by its lines
/// of action (seed 000 §5, after Kohout et al.). At rest every vertex is bound to the nearest
/// line of action: the arc-length parameter of its closest point and its offset in the line's
/// rotation-minimising frame there. Vertices near the attachment areas follow their bone
/// rigidly. Per frame the current lines give every vertex a guidance position and a local map
/// (the frame's rotation, a stretch along the line with the inverse square-root stretch across
/// it), and the surface is the least-squares fit of its rotated rest edge vectors (the gradient
/// form of the Δ-coordinates) to those maps, the attachment targets and, weakly, the guidance:
///
///   min Σ_edges |x_i − x_j − ½(A_i + A_j)(r_i − r_j)|² + w_a Σ_att |x_a − t_a|² + w_g Σ |x − g|²
///
/// whose matrix (graph Laplacian + weights) is factorised once per muscle at construction, so a
/// frame costs back-substitutions. The rest volume is then restored exactly: x moves along
/// d = M⁻¹ ∂V/∂x (zero at attachment vertices), V(x + λd) is a cubic in λ solved in closed form
/// (the real root nearest 0). Optionally vertices found inside bones (a signed-distance query
/// on the bone's AABB tree, skipped for vertices that have not moved as far as their rest
/// clearance) are pulled to the bone surface plus a margin by soft constraints, and the
/// energy is solved again over their neighbourhood (the rest of the surface held), passes
/// repeating while vertices are still inside.
#include <geometry/aabb_tree.hpp>
#include <geometry/triangle_mesh.hpp>
#include <model/patient_model.hpp>

#include <Eigen/Core>

#include <memory>
#include <span>
#include <vector>

namespace msk::wrapping {

/// The polyline `points` resampled to `n` points evenly spaced by arc length (first and last
/// points kept exactly). Units are those of the input (m).
/// \throws std::invalid_argument when there are fewer than 2 points, n < 2, a point is not
///   finite or the polyline has zero length.
std::vector<Eigen::Vector3d> resample_polyline(const std::vector<Eigen::Vector3d>& points, int n);

/// Settings of a MuscleDeformer. Weights multiply squared residuals (m²) in the energy; the
/// edge terms have weight 1.
struct DeformationOptions {
  double attachment_radius_m = 0.005;  ///< vertices this close to an area point are attached
  double attachment_weight = 1e3;      ///< of |x_a − bone target|²
  /// Free vertices within this distance of an attached vertex blend their guidance from that
  /// bone's rigid motion (at the attached vertex) to their line's (at the band's edge), so the
  /// surface does not crease where the two meet.
  double attachment_band_m = 0.02;
  double guidance_weight = 1e-3;           ///< of |x − guidance position|² (keeps the system definite)
  bool preserve_volume = true;             ///< restore the rest volume after each solve
  int volume_iterations = 3;               ///< at most this many cubic line searches
  double volume_tolerance_percent = 1e-6;  ///< stop the line searches below this error
  bool bone_impenetrability = false;       ///< push vertices out of the bones given to deform()
  int collision_passes = 3;                ///< detect-and-resolve passes when impenetrable
  /// Targets lie this far outside the bone surface: the untangling steps after a push-out
  /// move vertices by up to about a millimetre, and this keeps them out of the bone.
  double collision_margin_m = 0.002;
  double collision_weight = 1e3;  ///< of |x_c − pushed-out target|²
  int collision_rings = 4;        ///< rings around pushed vertices re-solved with them
  /// Node spacing (m) of the signed-distance grid kept per bone obstacle given with clearances
  /// (0: none). Its nodes are computed when first needed and bound the distance of the points
  /// near them, which then need no query; the push-out is the same with or without it.
  double obstacle_grid_m = 0.001;
  /// Umbrella-smoothing steps on the neighbourhood of inverted triangles after the solve (0:
  /// none); the volume is restored after them.
  int untangle_iterations = 4;
  int line_points = 32;  ///< rest and current lines are resampled to this count
};

/// A surface the muscle must not enter: a bone, as an AABB tree of its closed rest-pose mesh
/// (not owned: it must outlive the deform() call) with the bone's motion rest → current, or a
/// neighbouring muscle, as a tree of its current deformed surface with the identity motion
/// (muscle–muscle impenetrability, see neighbours.hpp); optionally the
/// muscle's rest clearance from it (MuscleDeformer::clearance; not owned). A vertex that has
/// moved, relative to the bone, less than its clearance cannot have entered it and is not
/// tested, which leaves few queries per frame.
struct BoneObstacle {
  const geometry::AabbTree* tree = nullptr;
  model::Pose motion;
  std::span<const double> clearance_m{};  ///< per vertex (m), or empty: test every vertex
};

/// One deformed frame and its diagnostics.
struct DeformationFrame {
  geometry::VertexMatrix vertices;  ///< current positions (m), rest vertex order
  double volume_m3 = 0;             ///< enclosed volume of `vertices`
  double volume_error_percent = 0;  ///< 100 (V − V_rest) / V_rest
  double attachment_drift_m = 0;    ///< largest |x_a − bone motion · r_a| over attachment vertices
  /// Non-attachment vertices inside a bone after the solve (−1 when no bones were given);
  /// `penetrating_before` counts them after the first solve, before any push-out pass.
  int penetrating_vertices = -1;
  int penetrating_before = -1;
  int inverted_triangles = 0;         ///< normal turned > 90° from its guidance rotation × rest normal
  int inverted_triangles_before = 0;  ///< the same before the untangling steps
  double solve_time_s = 0;            ///< wall time of deform()
  int iterations = 0;                 ///< volume line searches plus collision passes taken
};

/// The deformation of one muscle surface, factorised once; deform() is const and may run
/// concurrently on one object. Valid once constructed.
class MuscleDeformer {
 public:
  /// Binds `rest` to `rest_lines` and factorises the system.
  /// \param rest the muscle's closed, outward-oriented rest surface (m).
  /// \param rest_lines its lines of action at rest (≥ 1 polyline of ≥ 2 finite points, positive
  ///   length; resampled to options.line_points).
  /// \param origin_area, insertion_area attachment area points (rest model frame, m) on the
  ///   origin and insertion bones; each vertex within attachment_radius_m of an area point, and
  ///   the vertex nearest to each area point, follows that bone.
  /// \throws std::invalid_argument naming the problem: a mesh that fails check(), is not closed
  ///   (boundary edges) or has non-positive volume, no or degenerate lines, an empty or
  ///   non-finite area, non-positive weights or counts.
  /// \throws std::runtime_error when the factorisation fails.
  MuscleDeformer(const geometry::TriangleMesh& rest, const std::vector<std::vector<Eigen::Vector3d>>& rest_lines,
                 const std::vector<model::Landmark>& origin_area, const std::vector<model::Landmark>& insertion_area,
                 const DeformationOptions& options = {});
  ~MuscleDeformer();
  MuscleDeformer(MuscleDeformer&&) noexcept;
  MuscleDeformer& operator=(MuscleDeformer&&) noexcept;
  MuscleDeformer(const MuscleDeformer&) = delete;
  MuscleDeformer& operator=(const MuscleDeformer&) = delete;

  /// The surface for the current lines of action and bone motions.
  /// \param current_lines one polyline per rest line, same order (any point count ≥ 2; they are
  ///   resampled by arc length), lab/model frame (m).
  /// \param origin_motion, insertion_motion rest → current motion of the origin and insertion
  ///   bones (unit quaternion, finite).
  /// \param bones obstacles for the penetration count, and for the push-out when
  ///   options.bone_impenetrability (each tree closed()).
  /// \throws std::invalid_argument for a line count mismatch, a degenerate or non-finite line,
  ///   a non-finite or non-unit pose, a null or open bone tree.
  DeformationFrame deform(const std::vector<std::vector<Eigen::Vector3d>>& current_lines,
                          const model::Pose& origin_motion, const model::Pose& insertion_motion,
                          std::span<const BoneObstacle> bones = {}) const;

  /// Per rest vertex, its distance from `bone` (the rest-pose tree, same frame as the muscle),
  /// 0 for a vertex inside it: the clearance of a BoneObstacle. One closest-point query per
  /// vertex; compute it once per muscle and bone.
  /// \throws std::invalid_argument when the tree is not closed().
  std::vector<double> clearance(const geometry::AabbTree& bone) const;

  const DeformationOptions& options() const noexcept;
  double rest_volume_m3() const noexcept;
  /// Vertices attached to the origin (0) or insertion (1) bone, or −1 (free), per vertex.
  const std::vector<int>& attachment() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace msk::wrapping
