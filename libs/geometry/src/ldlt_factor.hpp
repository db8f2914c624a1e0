#pragma once
// The numeric core of SparseLdlt: an up-looking sparse LDLᵀ factorisation (each row of L is
// found by a sparse triangular solve whose pattern is the row's reach in the elimination
// tree), after Davis, "Algorithm 849: A concise sparse Cholesky factorization package",
// ACM TOMS 31(4), 2005.
#include <geometry/sparse_ldlt.hpp>

#include <cstdint>
#include <vector>

namespace msk::geometry::detail {

/// The lower triangle of a symmetric matrix (diagonal included), by rows, in the order of
/// elimination: row i's entries (column[k] ≤ i, value[k]) at k in [start[i], start[i+1]), in any
/// order; repeated entries add up.
struct LowerRows {
  std::vector<int32_t> start, column;
  std::vector<double> value;
  int32_t size() const { return static_cast<int32_t>(start.size()) - 1; }
};

/// Factorises c = L D Lᵀ into f's strictly lower unit L by columns (rows ascending), by rows
/// (columns ascending) and D⁻¹.
/// \throws std::runtime_error naming the row when a pivot is not positive and finite (c is not
///   positive definite).
void factorise_up_looking(const LowerRows& c, SparseLdlt::Factor& f);

}  // namespace msk::geometry::detail
