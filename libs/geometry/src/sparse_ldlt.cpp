// SparseLdlt: Eigen's approximate minimum degree ordering, the up-looking factorisation of
// ldlt_factor.cpp into flat arrays (by columns and by rows) and the vertex-block solves.
#include <geometry/sparse_ldlt.hpp>

#include "ldlt_factor.hpp"

#include <Eigen/OrderingMethods>

#include <algorithm>
#include <utility>

#include <stdexcept>
#include <string>

namespace msk::geometry {

namespace {

/// Where each row of `a` goes in its approximate minimum degree order, found as Eigen's
/// simplicial factorisations find it (on the full symmetric pattern of a's lower triangle).
std::vector<int32_t> amd_positions(const Eigen::SparseMatrix<double>& a) {
  Eigen::SparseMatrix<double> full;
  full = a.selfadjointView<Eigen::Lower>();
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> inverse;
  Eigen::AMDOrdering<int>()(full, inverse);  // the ordering's inverse: position -> row
  std::vector<int32_t> position(static_cast<size_t>(a.rows()));
  for (Eigen::Index k = 0; k < a.rows(); ++k) position[static_cast<size_t>(inverse.indices()[k])] = static_cast<int32_t>(k);
  return position;
}

/// The lower triangle of P a Pᵀ by rows, P taking row i to position[i]; a's lower triangle is read.
detail::LowerRows permuted_lower_rows(const Eigen::SparseMatrix<double>& a, const std::vector<int32_t>& position) {
  const auto n = static_cast<size_t>(a.rows());
  detail::LowerRows c;
  c.start.assign(n + 1, 0);
  const auto place = [&](Eigen::Index i, Eigen::Index j) {
    const int32_t pi = position[static_cast<size_t>(i)], pj = position[static_cast<size_t>(j)];
    return std::pair{std::max(pi, pj), std::min(pi, pj)};
  };
  for (Eigen::Index j = 0; j < a.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(a, j); it; ++it)
      if (it.row() >= j) ++c.start[static_cast<size_t>(place(it.row(), j).first) + 1];
  for (size_t i = 0; i < n; ++i) c.start[i + 1] += c.start[i];
  c.column.resize(static_cast<size_t>(c.start[n]));
  c.value.resize(c.column.size());
  std::vector<int32_t> next(c.start.begin(), c.start.end() - 1);
  for (Eigen::Index j = 0; j < a.outerSize(); ++j)
    for (Eigen::SparseMatrix<double>::InnerIterator it(a, j); it; ++it)
      if (it.row() >= j) {
        const auto [r, col] = place(it.row(), j);
        const auto at = static_cast<size_t>(next[static_cast<size_t>(r)]++);
        c.column[at] = col;
        c.value[at] = it.value();
      }
  return c;
}

}  // namespace

SparseLdlt::SparseLdlt(const Eigen::SparseMatrix<double>& a, Ordering ordering) {
  if (a.rows() != a.cols())
    throw std::invalid_argument("SparseLdlt: the matrix is " + std::to_string(a.rows()) + " x " +
                                std::to_string(a.cols()) + ", not square");
  if (ordering == Ordering::amd) {
    permuted_ = amd_positions(a);
  } else {
    permuted_.resize(static_cast<size_t>(a.rows()));
    for (size_t i = 0; i < permuted_.size(); ++i) permuted_[i] = static_cast<int32_t>(i);
  }
  detail::factorise_up_looking(permuted_lower_rows(a, permuted_), factor_);
}

namespace {

/// Σ_k values[k] · v[C idx[k] + c] over k in [begin, end), for each c, into out. Four partial
/// sums per column: one sum would be a chain of dependent additions, one per entry, and the
/// sweeps would wait on it rather than on memory.
template <int C>
void gathered_sum(double* out, const double* v, int32_t begin, int32_t end, const int32_t* idx, const double* values) {
  double a0[C] = {}, a1[C] = {}, a2[C] = {}, a3[C] = {};
  int32_t k = begin;
  for (; k + 3 < end; k += 4) {
    const double* r0 = v + C * static_cast<Eigen::Index>(idx[k]);
    const double* r1 = v + C * static_cast<Eigen::Index>(idx[k + 1]);
    const double* r2 = v + C * static_cast<Eigen::Index>(idx[k + 2]);
    const double* r3 = v + C * static_cast<Eigen::Index>(idx[k + 3]);
    for (int c = 0; c < C; ++c) {
      a0[c] += values[k] * r0[c];
      a1[c] += values[k + 1] * r1[c];
      a2[c] += values[k + 2] * r2[c];
      a3[c] += values[k + 3] * r3[c];
    }
  }
  for (; k < end; ++k) {
    const double* r0 = v + C * static_cast<Eigen::Index>(idx[k]);
    for (int c = 0; c < C; ++c) a0[c] += values[k] * r0[c];
  }
  for (int c = 0; c < C; ++c) out[c] = (a0[c] + a1[c]) + (a2[c] + a3[c]);
}

/// The forward and backward sweeps of L D Lᵀ over C interleaved right-hand sides (row j's C
/// values at v[C j]), in the factor's order. Both gather: row j of L z = P b sums the final
/// rows above it (L by rows), row j of Lᵀ w = D⁻¹ z those below it (L by columns). A gather
/// only loads and keeps its sums in registers, where a scatter would load and store a row
/// per entry.
template <int C>
void sweep(double* v, Eigen::Index n, const SparseLdlt::Factor& f) {
  double s[C];
  for (Eigen::Index j = 0; j < n; ++j) {
    gathered_sum<C>(s, v, f.row_start[j], f.row_start[j + 1], f.column.data(), f.row_value.data());
    for (int c = 0; c < C; ++c) v[C * j + c] -= s[c];
  }
  for (Eigen::Index j = n - 1; j >= 0; --j) {
    gathered_sum<C>(s, v, f.column_start[j], f.column_start[j + 1], f.row.data(), f.column_value.data());
    for (int c = 0; c < C; ++c) v[C * j + c] = v[C * j + c] * f.inverse_diagonal[j] - s[c];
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
  sweep<3>(y.data(), n, factor_);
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
  sweep<6>(y.data(), n, factor_);
  std::array<VertexMatrix, 2> x{VertexMatrix(n, 3), VertexMatrix(n, 3)};
  for (Eigen::Index i = 0; i < n; ++i) {
    const double* r = y.data() + 6 * static_cast<Eigen::Index>(permuted_[static_cast<size_t>(i)]);
    for (int k = 0; k < 3; ++k) x[0](i, k) = r[k], x[1](i, k) = r[3 + k];
  }
  return x;
}

VertexMatrix solve_spd(const Eigen::SparseMatrix<double>& a, const VertexMatrix& b, SparseLdlt::Ordering ordering) {
  return SparseLdlt(a, ordering).solve(b);
}

}  // namespace msk::geometry
