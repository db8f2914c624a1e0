// SparseLdlt: Eigen's simplicial LDLᵀ for the ordering and the numbers, its factor copied
// into flat arrays, by columns and by rows, that the vertex-block solve walks.
#include <geometry/sparse_ldlt.hpp>

#include <Eigen/SparseCholesky>

#include <stdexcept>
#include <string>

namespace msk::geometry {

namespace {

/// Eigen's simplicial LDLᵀ of `a` with the ordering `Order`, handed to `take`. \throws as
/// SparseLdlt's constructor.
template <typename Order, typename Take>
void factorise(const Eigen::SparseMatrix<double>& a, Take&& take) {
  if (a.rows() != a.cols())
    throw std::invalid_argument("SparseLdlt: the matrix is " + std::to_string(a.rows()) + " x " +
                                std::to_string(a.cols()) + ", not square");
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Order> ldlt(a);
  if (ldlt.info() != Eigen::Success)
    throw std::runtime_error("SparseLdlt: the factorisation of the " + std::to_string(a.rows()) +
                             "-row system failed (not positive definite)");
  take(ldlt);
}

}  // namespace

SparseLdlt::SparseLdlt(const Eigen::SparseMatrix<double>& a, Ordering ordering) {
  const auto keep = [this](const auto& ldlt) { take(ldlt); };
  if (ordering == Ordering::amd)
    factorise<Eigen::AMDOrdering<int>>(a, keep);
  else
    factorise<Eigen::NaturalOrdering<int>>(a, keep);
}

template <typename Ldlt>
void SparseLdlt::take(const Ldlt& ldlt) {
  const auto n = static_cast<size_t>(ldlt.rows());
  const auto& p = ldlt.permutationP().indices();
  permuted_.resize(n);
  for (size_t i = 0; i < n; ++i) permuted_[i] = p.size() == 0 ? static_cast<int32_t>(i) : p[static_cast<Eigen::Index>(i)];
  const Eigen::SparseMatrix<double>& l = ldlt.matrixL().nestedExpression();
  Factor& f = factor_;
  f.column_start.reserve(n + 1);
  f.column_start.push_back(0);
  f.row_start.assign(n + 1, 0);
  for (Eigen::Index j = 0; j < l.outerSize(); ++j) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(l, j); it; ++it)
      if (it.row() > j) {  // the unit diagonal is implicit
        f.row.push_back(static_cast<int32_t>(it.row()));
        f.column_value.push_back(it.value());
        ++f.row_start[static_cast<size_t>(it.row()) + 1];
      }
    f.column_start.push_back(static_cast<int32_t>(f.row.size()));
  }
  // The same entries by rows: walking the columns in order fills each row's columns ascending.
  for (size_t i = 0; i < n; ++i) f.row_start[i + 1] += f.row_start[i];
  std::vector<int32_t> fill(f.row_start.begin(), f.row_start.end() - 1);
  f.column.resize(f.row.size());
  f.row_value.resize(f.row.size());
  for (size_t j = 0; j < n; ++j)
    for (int32_t k = f.column_start[j]; k < f.column_start[j + 1]; ++k) {
      const auto at = static_cast<size_t>(fill[static_cast<size_t>(f.row[static_cast<size_t>(k)])]++);
      f.column[at] = static_cast<int32_t>(j);
      f.row_value[at] = f.column_value[static_cast<size_t>(k)];
    }
  const auto& d = ldlt.vectorD();
  f.inverse_diagonal.resize(n);
  for (size_t i = 0; i < n; ++i) f.inverse_diagonal[i] = 1 / d[static_cast<Eigen::Index>(i)];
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
