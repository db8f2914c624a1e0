// SparseLdlt: Eigen's simplicial LDLᵀ for the ordering and the numbers, its factor copied
// into flat arrays that the vertex-block solve walks.
#include <geometry/sparse_ldlt.hpp>

#include <Eigen/SparseCholesky>

#include <stdexcept>
#include <string>

namespace msk::geometry {

SparseLdlt::SparseLdlt(const Eigen::SparseMatrix<double>& a) {
  if (a.rows() != a.cols())
    throw std::invalid_argument("SparseLdlt: the matrix is " + std::to_string(a.rows()) + " x " +
                             std::to_string(a.cols()) + ", not square");
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(a);
  if (ldlt.info() != Eigen::Success)
    throw std::runtime_error("SparseLdlt: the factorisation of the " + std::to_string(a.rows()) +
                             "-row system failed (not positive definite)");
  const auto n = static_cast<size_t>(a.rows());
  const auto& p = ldlt.permutationP().indices();
  permuted_.resize(n);
  for (size_t i = 0; i < n; ++i) permuted_[i] = p[static_cast<Eigen::Index>(i)];
  const Eigen::SparseMatrix<double>& l = ldlt.matrixL().nestedExpression();
  column_start_.reserve(n + 1);
  column_start_.push_back(0);
  for (Eigen::Index j = 0; j < l.outerSize(); ++j) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(l, j); it; ++it)
      if (it.row() > j) {  // the unit diagonal is implicit
        row_.push_back(static_cast<int32_t>(it.row()));
        value_.push_back(it.value());
      }
    column_start_.push_back(static_cast<int32_t>(row_.size()));
  }
  const auto& d = ldlt.vectorD();
  inverse_diagonal_.resize(n);
  for (size_t i = 0; i < n; ++i) inverse_diagonal_[i] = 1 / d[static_cast<Eigen::Index>(i)];
}

VertexMatrix SparseLdlt::solve(const VertexMatrix& b) const {
  const Eigen::Index n = size();
  if (b.rows() != n)
    throw std::invalid_argument("SparseLdlt::solve: " + std::to_string(b.rows()) + " rows for a " +
                                std::to_string(n) + "-row system");
  VertexMatrix y(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) y.row(permuted_[static_cast<size_t>(i)]) = b.row(i);
  double* v = y.data();
  const int32_t* start = column_start_.data();
  const int32_t* rows = row_.data();
  const double* values = value_.data();
  // L z = P b: once row j of z is final it is scattered into the rows below.
  for (Eigen::Index j = 0; j < n; ++j) {
    const double z0 = v[3 * j], z1 = v[3 * j + 1], z2 = v[3 * j + 2];
    for (int32_t k = start[j]; k < start[j + 1]; ++k) {
      double* r = v + 3 * static_cast<Eigen::Index>(rows[k]);
      r[0] -= values[k] * z0;
      r[1] -= values[k] * z1;
      r[2] -= values[k] * z2;
    }
  }
  // Lᵀ w = D⁻¹ z, from the last row up: row j gathers the rows below it; two sums per
  // coordinate (even and odd entries) halve the chain of dependent additions.
  for (Eigen::Index j = n - 1; j >= 0; --j) {
    const double s = inverse_diagonal_[static_cast<size_t>(j)];
    double w0 = v[3 * j] * s, w1 = v[3 * j + 1] * s, w2 = v[3 * j + 2] * s, u0 = 0, u1 = 0, u2 = 0;
    int32_t k = start[j];
    for (; k + 1 < start[j + 1]; k += 2) {
      const double* r = v + 3 * static_cast<Eigen::Index>(rows[k]);
      const double* q = v + 3 * static_cast<Eigen::Index>(rows[k + 1]);
      w0 -= values[k] * r[0];
      w1 -= values[k] * r[1];
      w2 -= values[k] * r[2];
      u0 -= values[k + 1] * q[0];
      u1 -= values[k + 1] * q[1];
      u2 -= values[k + 1] * q[2];
    }
    if (k < start[j + 1]) {
      const double* r = v + 3 * static_cast<Eigen::Index>(rows[k]);
      w0 -= values[k] * r[0];
      w1 -= values[k] * r[1];
      w2 -= values[k] * r[2];
    }
    v[3 * j] = w0 + u0;
    v[3 * j + 1] = w1 + u1;
    v[3 * j + 2] = w2 + u2;
  }
  VertexMatrix x(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) x.row(i) = y.row(permuted_[static_cast<size_t>(i)]);
  return x;
}

VertexMatrix solve_spd(const Eigen::SparseMatrix<double>& a, const VertexMatrix& b) { return SparseLdlt(a).solve(b); }

}  // namespace msk::geometry
