#pragma once
/// \file The harmonic scalar field of seed 001 ("Muscle Geometry Decomposition", Fig. 2b): a
/// piecewise-linear field over a closed muscle surface, 0 on the origin attachment vertices, 1 on
/// the insertion ones and discrete-harmonic everywhere else, whose isolines are the sections the
/// fibre template is mapped onto.
///
/// Weights: the cotangent Laplacian, w_ij = (cot α_ij + cot β_ij) / 2 summed over the triangles
/// of edge ij, with each edge weight clamped from below to kMinimumEdgeWeight (a dimensionless
/// cotangent, so independent of the mesh scale). Obtuse triangles give negative cotangent
/// weights, which would break the discrete maximum principle; with every weight positive each
/// free value is a convex combination of its neighbours', so the field has no interior extrema
/// and stays within [0, 1]. On meshes without negative weights the clamp changes nothing but
/// the (near-)zero weights of right angles. Cotangents of near-degenerate corners are capped at
/// ±kMaximumCotangent so a sliver cannot swamp the system.
#include <geometry/triangle_mesh.hpp>

#include <Eigen/Core>

#include <memory>
#include <vector>

namespace msk::fibres {

/// The lower bound of an edge weight (a cotangent; see the file comment).
inline constexpr double kMinimumEdgeWeight = 1e-3;
/// The bound on the magnitude of one corner's cotangent.
inline constexpr double kMaximumCotangent = 1e4;

/// The surface's half of a harmonic field, which needs no fixed vertex sets: every edge's
/// clamped cotangent weight and a fill-reducing elimination order of the vertices (AMD on the
/// whole vertex graph; a solver eliminates its free vertices in that order). Built while the
/// attachment vertices are found, it takes the ordering, as costly as the numeric
/// factorisation, off their path. Immutable after construction. A moved-from object may only
/// be destroyed or assigned to.
class CotangentLaplacian {
 public:
  /// \param mesh a closed surface (every edge shared by at least two triangles; triangles with a
  ///   repeated index are ignored), vertices in metres. The mesh is not kept.
  /// \throws std::invalid_argument when `mesh` fails check() or is open (naming the number of
  ///   boundary edges and the first).
  explicit CotangentLaplacian(const geometry::TriangleMesh& mesh);
  ~CotangentLaplacian();
  CotangentLaplacian(CotangentLaplacian&&) noexcept;
  CotangentLaplacian& operator=(CotangentLaplacian&&) noexcept;
  CotangentLaplacian(const CotangentLaplacian&) = delete;
  CotangentLaplacian& operator=(const CotangentLaplacian&) = delete;

  Eigen::Index vertex_count() const noexcept;

 private:
  friend class HarmonicFieldSolver;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The harmonic field of one mesh and one pair of fixed vertex sets, factorised once (sparse
/// LDLᵀ, Eigen's SimplicialLDLT in the CotangentLaplacian's AMD order) so further solves with
/// other fixed values cost back-substitutions only. Immutable after construction; solve() may
/// run concurrently. A moved-from solver may only be destroyed or assigned to.
class HarmonicFieldSolver {
 public:
  /// Builds and factorises the Laplacian of `mesh` restricted to the free vertices:
  /// HarmonicFieldSolver(CotangentLaplacian(mesh), origin, insertion).
  /// \param mesh as CotangentLaplacian takes it.
  /// \param origin, insertion fixed vertex indices (any order, duplicates allowed), e.g. from
  ///   attachment_vertices().
  /// \throws std::invalid_argument naming the problem: `mesh` fails check() or is open (the
  ///   number of boundary edges and the first), a set is empty or has an index out of range,
  ///   the sets overlap, or a vertex lies in a part of the mesh touching neither set (unused
  ///   vertices included), where the field is undefined (the first such vertex is named).
  /// \throws std::runtime_error when the factorisation fails.
  HarmonicFieldSolver(const geometry::TriangleMesh& mesh, const std::vector<Eigen::Index>& origin,
                      const std::vector<Eigen::Index>& insertion);
  /// The same from a mesh's Laplacian built beforehand (or on another thread).
  /// \throws as above, but for the mesh's own problems, which the CotangentLaplacian threw.
  HarmonicFieldSolver(const CotangentLaplacian& laplacian, const std::vector<Eigen::Index>& origin,
                      const std::vector<Eigen::Index>& insertion);
  ~HarmonicFieldSolver();
  HarmonicFieldSolver(HarmonicFieldSolver&&) noexcept;
  HarmonicFieldSolver& operator=(HarmonicFieldSolver&&) noexcept;
  HarmonicFieldSolver(const HarmonicFieldSolver&) = delete;
  HarmonicFieldSolver& operator=(const HarmonicFieldSolver&) = delete;

  /// The field, one value per vertex: 0 on the origin vertices, 1 on the insertion vertices,
  /// within [0, 1] elsewhere (the solution is clamped to [0, 1], which only removes rounding
  /// past the bounds). Throws std::runtime_error if the back-substitution fails.
  Eigen::VectorXd solve() const;
  /// As solve(), with the origin vertices held at `origin_value` and the insertion vertices at
  /// `insertion_value` (any finite values; the field is affine in them).
  /// \throws std::invalid_argument if a value is not finite; std::runtime_error as solve().
  Eigen::VectorXd solve(double origin_value, double insertion_value) const;

  Eigen::Index vertex_count() const noexcept;
  /// Vertices neither in the origin nor in the insertion set (the unknowns).
  Eigen::Index free_vertex_count() const noexcept;
  /// Edges whose cotangent weight was raised to kMinimumEdgeWeight (obtuse or right corners).
  Eigen::Index clamped_edge_count() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// One-off form: HarmonicFieldSolver(mesh, origin, insertion).solve(). Same preconditions
/// and exceptions.
Eigen::VectorXd harmonic_field(const geometry::TriangleMesh& mesh, const std::vector<Eigen::Index>& origin,
                               const std::vector<Eigen::Index>& insertion);

}  // namespace msk::fibres
