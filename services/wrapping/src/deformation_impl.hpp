#pragma once
// The state of a MuscleDeformer, shared by its construction (deformation.cpp) and its
// per-frame solve (deformation_frame.cpp).
#include "deformation_internal.hpp"

#include <wrapping/deformation.hpp>

#include <Eigen/Cholesky>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <array>
#include <cmath>
#include <memory>
#include <vector>

namespace msk::wrapping {

namespace detail {
/// \throws std::invalid_argument naming `what` when the pose is not finite or not unit.
void check_pose(const model::Pose& p, const char* what);
/// resample_polyline with the error prefixed by `where` and the line index.
std::vector<Eigen::Vector3d> resampled(const std::vector<Eigen::Vector3d>& line, int n, size_t index,
                                       const char* where);
}  // namespace detail

using geometry::VertexMatrix;

struct MuscleDeformer::Impl {
  DeformationOptions options;
  geometry::TriangleMatrix triangles;
  VertexMatrix rest;
  double rest_volume = 0;
  std::vector<detail::FramedLine> lines;
  std::vector<int> line_of;           ///< per vertex: bound line
  std::vector<double> u;              ///< per vertex: arc-length fraction on it
  std::vector<Eigen::Matrix3d> rest_frame;
  std::vector<Eigen::Vector3d> offset;  ///< in the rest frame's coordinates
  std::vector<int> attachment;          ///< -1 free, 0 origin, 1 insertion
  std::vector<std::array<Eigen::Index, 2>> edges;
  std::vector<Eigen::Vector3d> rest_normals;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt;

  /// The soft push-out constraints: vertices, their targets, Z = M⁻¹U and the Woodbury core.
  struct LowRank {
    std::vector<Eigen::Index> vertex;
    std::vector<Eigen::Vector3d> target;
    Eigen::MatrixXd z;
    Eigen::LDLT<Eigen::MatrixXd> core;
  };

  Eigen::Index n() const { return rest.rows(); }

  Eigen::MatrixXd solve(const Eigen::MatrixXd& b, const LowRank* lr) const {
    Eigen::MatrixXd y = ldlt.solve(b);
    if (lr != nullptr && !lr->vertex.empty()) {
      Eigen::MatrixXd uy(static_cast<Eigen::Index>(lr->vertex.size()), b.cols());
      for (size_t k = 0; k < lr->vertex.size(); ++k) uy.row(static_cast<Eigen::Index>(k)) = y.row(lr->vertex[k]);
      y -= lr->z * lr->core.solve(uy);
    }
    return y;
  }

  void rebuild(LowRank& lr) const {
    const auto k = static_cast<Eigen::Index>(lr.vertex.size());
    Eigen::MatrixXd u = Eigen::MatrixXd::Zero(n(), k);
    for (Eigen::Index c = 0; c < k; ++c) u(lr.vertex[static_cast<size_t>(c)], c) = 1;
    lr.z = ldlt.solve(u);
    Eigen::MatrixXd s = Eigen::MatrixXd::Identity(k, k) / options.collision_weight;
    for (Eigen::Index c = 0; c < k; ++c) s.row(c) += lr.z.row(lr.vertex[static_cast<size_t>(c)]);
    lr.core.compute(0.5 * (s + s.transpose()));
  }

  /// Moves x along M⁻¹∂V/∂x (zero at attachments) to the rest volume; returns the searches.
  int restore_volume(VertexMatrix& x, const LowRank* lr) const {
    int searches = 0;
    for (; searches < options.volume_iterations; ++searches) {
      const double v = detail::volume(x, triangles, x.colwise().mean().transpose());
      if (std::abs(100 * (v - rest_volume) / rest_volume) <= options.volume_tolerance_percent) break;
      VertexMatrix g = detail::volume_gradient(x, triangles);
      for (Eigen::Index i = 0; i < n(); ++i)
        if (attachment[static_cast<size_t>(i)] >= 0) g.row(i).setZero();
      VertexMatrix d = solve(g, lr);
      for (Eigen::Index i = 0; i < n(); ++i)
        if (attachment[static_cast<size_t>(i)] >= 0) d.row(i).setZero();
      auto c = detail::volume_cubic(x, d, triangles);
      c[0] -= rest_volume;
      const double lambda = detail::cubic_root_nearest_zero(c);
      if (!std::isfinite(lambda)) break;
      x += lambda * d;
    }
    return searches;
  }
};

}  // namespace msk::wrapping
