#pragma once
// The Laplacian least-squares system of all stacked surfaces: edge-vector terms (the
// gradient form of the differential coordinates, whose normal equations are L x = L-style δ),
// soft linear constraints on barycentric combinations of vertices and a weak prior. The
// matrix is factorised once with CHOLMOD; each right-hand side costs back-substitutions.
#include <geometry/triangle_mesh.hpp>

#include <Eigen/Core>

#include <array>
#include <memory>
#include <vector>

namespace msk::scaling::detail {

/// Σ coefficient·x_vertex ≈ base + ½(F_u + F_v)·offset, with weight w (squared in the
/// energy), where F are the vertices' current local maps: a rest offset turns and stretches
/// with the surface it hangs from, and follows each refinement.
struct LinearConstraint {
  std::array<Eigen::Index, 6> vertex{};
  std::array<double, 6> coefficient{};
  int terms = 0;
  Eigen::Vector3d base = Eigen::Vector3d::Zero();
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();
  Eigen::Index local_u = 0;
  Eigen::Index local_v = 0;
  double weight = 1;
};

/// An undirected edge between stacked vertices.
using Edge = std::array<Eigen::Index, 2>;

class LaplacianSolver {
 public:
  /// Assembles and factorises. `prior_weight` > 0 keeps the matrix positive definite.
  /// \throws std::runtime_error naming CHOLMOD's status when the factorisation fails.
  LaplacianSolver(Eigen::Index vertices, std::vector<Edge> edges, std::vector<LinearConstraint> constraints,
                  double prior_weight);
  ~LaplacianSolver();
  LaplacianSolver(const LaplacianSolver&) = delete;
  LaplacianSolver& operator=(const LaplacianSolver&) = delete;

  /// Positions minimising Σ|x_i - x_j - e_ij|² + Σ w²|c·x - rhs|² + ε²|x - prior|², where
  /// `edge_vectors` holds e_ij per edge (same order as the edges given), `prior` one row per
  /// vertex and `local` the local map F of every vertex (for the constraints' right-hand sides).
  geometry::VertexMatrix solve(const std::vector<Eigen::Vector3d>& edge_vectors, const geometry::VertexMatrix& prior,
                               const std::vector<Eigen::Matrix3d>& local) const;

  const std::vector<Edge>& edges() const { return edges_; }
  const std::vector<LinearConstraint>& constraints() const { return constraints_; }

 private:
  struct Factor;
  Eigen::Index n_;
  std::vector<Edge> edges_;
  std::vector<LinearConstraint> constraints_;
  double prior_weight_;
  std::unique_ptr<Factor> factor_;
};

/// The unique undirected edges of a mesh, offset by `first` (its first stacked row).
std::vector<Edge> mesh_edges(const geometry::TriangleMesh& mesh, Eigen::Index first);

}  // namespace msk::scaling::detail
