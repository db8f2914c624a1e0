#include "laplacian_solver.hpp"

#include <Eigen/CholmodSupport>
#include <Eigen/SparseCore>

#include <algorithm>
#include <stdexcept>

namespace msk::scaling::detail {

struct LaplacianSolver::Factor {
  Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>> llt;
};

LaplacianSolver::LaplacianSolver(Eigen::Index vertices, std::vector<Edge> edges,
                                 std::vector<LinearConstraint> constraints, double prior_weight)
    : n_(vertices),
      edges_(std::move(edges)),
      constraints_(std::move(constraints)),
      prior_weight_(prior_weight),
      factor_(std::make_unique<Factor>()) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(edges_.size() * 4 + constraints_.size() * 36 + static_cast<size_t>(n_));
  for (const auto& [i, j] : edges_) {
    t.emplace_back(i, i, 1.0);
    t.emplace_back(j, j, 1.0);
    t.emplace_back(i, j, -1.0);
    t.emplace_back(j, i, -1.0);
  }
  for (const auto& c : constraints_) {
    const double w2 = c.weight * c.weight;
    for (int a = 0; a < c.terms; ++a)
      for (int b = 0; b < c.terms; ++b)
        t.emplace_back(c.vertex[static_cast<size_t>(a)], c.vertex[static_cast<size_t>(b)],
                       w2 * c.coefficient[static_cast<size_t>(a)] * c.coefficient[static_cast<size_t>(b)]);
  }
  for (Eigen::Index i = 0; i < n_; ++i) t.emplace_back(i, i, prior_weight_ * prior_weight_);
  Eigen::SparseMatrix<double> m(n_, n_);
  m.setFromTriplets(t.begin(), t.end());
  factor_->llt.compute(m);
  if (factor_->llt.info() != Eigen::Success)
    throw std::runtime_error("CHOLMOD could not factorise the Laplacian system (" + std::to_string(n_) +
                             " vertices): not positive definite or out of memory");
}

LaplacianSolver::~LaplacianSolver() = default;

geometry::VertexMatrix LaplacianSolver::solve(const std::vector<Eigen::Vector3d>& edge_vectors,
                                              const geometry::VertexMatrix& prior,
                                              const std::vector<Eigen::Matrix3d>& local) const {
  if (edge_vectors.size() != edges_.size() || prior.rows() != n_ || static_cast<Eigen::Index>(local.size()) != n_)
    throw std::invalid_argument("LaplacianSolver::solve: one edge vector per edge and one prior row per vertex");
  Eigen::MatrixXd b = prior_weight_ * prior_weight_ * Eigen::MatrixXd(prior);
  for (size_t e = 0; e < edges_.size(); ++e) {
    b.row(edges_[e][0]) += edge_vectors[e].transpose();
    b.row(edges_[e][1]) -= edge_vectors[e].transpose();
  }
  for (const auto& c : constraints_) {
    const double w2 = c.weight * c.weight;
    const Eigen::Vector3d rhs =
        c.base + 0.5 * (local[static_cast<size_t>(c.local_u)] + local[static_cast<size_t>(c.local_v)]) * c.offset;
    for (int a = 0; a < c.terms; ++a)
      b.row(c.vertex[static_cast<size_t>(a)]) += w2 * c.coefficient[static_cast<size_t>(a)] * rhs.transpose();
  }
  const Eigen::MatrixXd x = factor_->llt.solve(b);
  if (factor_->llt.info() != Eigen::Success) throw std::runtime_error("CHOLMOD back-substitution failed");
  return x;
}

std::vector<Edge> mesh_edges(const geometry::TriangleMesh& mesh, Eigen::Index first) {
  std::vector<Edge> out;
  out.reserve(static_cast<size_t>(mesh.triangle_count()) * 3);
  for (Eigen::Index t = 0; t < mesh.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) {
      Eigen::Index a = mesh.triangles(t, k), b = mesh.triangles(t, (k + 1) % 3);
      if (a == b) continue;
      if (a > b) std::swap(a, b);
      out.push_back({first + a, first + b});
    }
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace msk::scaling::detail
