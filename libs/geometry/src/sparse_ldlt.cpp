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

namespace {

/// The forward and backward sweeps of L D Lᵀ over C interleaved right-hand sides (row j's C
/// values at v[C j]), in the factor's order.
template <int C>
void sweep(double* v, Eigen::Index n, const int32_t* start, const int32_t* rows, const double* values,
           const double* inverse_diagonal) {
  // L z = P b: once row j of z is final it is scattered into the rows below.
  for (Eigen::Index j = 0; j < n; ++j) {
    double z[C];
    for (int c = 0; c < C; ++c) z[c] = v[C * j + c];
    for (int32_t k = start[j]; k < start[j + 1]; ++k) {
      double* r = v + C * static_cast<Eigen::Index>(rows[k]);
      for (int c = 0; c < C; ++c) r[c] -= values[k] * z[c];
    }
  }
  // Lᵀ w = D⁻¹ z, from the last row up: row j gathers the rows below it; two sums per value
  // (even and odd entries) halve the chain of dependent additions.
  for (Eigen::Index j = n - 1; j >= 0; --j) {
    double w[C], u[C];
    for (int c = 0; c < C; ++c) w[c] = v[C * j + c] * inverse_diagonal[j], u[c] = 0;
    int32_t k = start[j];
    for (; k + 1 < start[j + 1]; k += 2) {
      const double* r = v + C * static_cast<Eigen::Index>(rows[k]);
      const double* q = v + C * static_cast<Eigen::Index>(rows[k + 1]);
      for (int c = 0; c < C; ++c) {
        w[c] -= values[k] * r[c];
        u[c] -= values[k + 1] * q[c];
      }
    }
    if (k < start[j + 1]) {
      const double* r = v + C * static_cast<Eigen::Index>(rows[k]);
      for (int c = 0; c < C; ++c) w[c] -= values[k] * r[c];
    }
    for (int c = 0; c < C; ++c) v[C * j + c] = w[c] + u[c];
  }
}

}  // namespace

void SparseLdlt::check_rows(const VertexMatrix& b) const {
  if (b.rows() != size())
    throw std::invalid_argument("SparseLdlt::solve: " + std::to_string(b.rows()) + " rows for a " +
                                std::to_string(size()) + "-row system");
}

VertexMatrix SparseLdlt::solve(const VertexMatrix& b) const {
  check_rows(b);
  const Eigen::Index n = size();
  VertexMatrix y(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) y.row(permuted_[static_cast<size_t>(i)]) = b.row(i);
  sweep<3>(y.data(), n, column_start_.data(), row_.data(), value_.data(), inverse_diagonal_.data());
  VertexMatrix x(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) x.row(i) = y.row(permuted_[static_cast<size_t>(i)]);
  return x;
}

std::array<VertexMatrix, 2> SparseLdlt::solve(const VertexMatrix& b, const VertexMatrix& c) const {
  check_rows(b);
  check_rows(c);
  const Eigen::Index n = size();
  std::vector<double> y(static_cast<size_t>(6 * n));
  for (Eigen::Index i = 0; i < n; ++i) {
    double* r = y.data() + 6 * static_cast<Eigen::Index>(permuted_[static_cast<size_t>(i)]);
    for (int k = 0; k < 3; ++k) r[k] = b(i, k), r[3 + k] = c(i, k);
  }
  sweep<6>(y.data(), n, column_start_.data(), row_.data(), value_.data(), inverse_diagonal_.data());
  std::array<VertexMatrix, 2> x{VertexMatrix(n, 3), VertexMatrix(n, 3)};
  for (Eigen::Index i = 0; i < n; ++i) {
    const double* r = y.data() + 6 * static_cast<Eigen::Index>(permuted_[static_cast<size_t>(i)]);
    for (int k = 0; k < 3; ++k) x[0](i, k) = r[k], x[1](i, k) = r[3 + k];
  }
  return x;
}

VertexMatrix solve_spd(const Eigen::SparseMatrix<double>& a, const VertexMatrix& b) { return SparseLdlt(a).solve(b); }

}  // namespace msk::geometry
