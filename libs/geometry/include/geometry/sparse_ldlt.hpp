#pragma once
/// \file An LDLᵀ factorisation of a sparse symmetric positive definite matrix over the vertices
/// of a mesh, whose solve takes a vertex block (n × 3, row-major: the three coordinates of every
/// vertex as right-hand sides) in one sweep of the factor. The factor is read once per direction
/// instead of once per column, and each of its entries updates a vertex's three coordinates,
/// which lie next to each other in memory. Factorise once, solve per frame.
#include <geometry/triangle_mesh.hpp>

#include <Eigen/SparseCore>

#include <array>
#include <cstdint>
#include <vector>

namespace msk::geometry {

class SparseLdlt {
 public:
  /// The elimination order of the factorisation.
  enum class Ordering {
    amd,      ///< a fill-reducing one computed from a's pattern (approximate minimum degree)
    as_given  ///< a's own row order, for a matrix whose rows are already in a good one
  };

  /// Factorises `a` (square, symmetric positive definite; only its lower triangle is read)
  /// in the elimination order `ordering`.
  /// \throws std::invalid_argument when `a` is not square; std::runtime_error naming the size
  ///   when the factorisation fails (`a` is not positive definite).
  explicit SparseLdlt(const Eigen::SparseMatrix<double>& a, Ordering ordering = Ordering::amd);

  /// a⁻¹ b, every column of b a right-hand side (b.rows() == size()); units those of b over a's.
  /// \throws std::invalid_argument for a row count mismatch.
  VertexMatrix solve(const VertexMatrix& b) const;
  /// {a⁻¹ b, a⁻¹ c} in one sweep of the factor, which costs little more than one solve: the
  /// factor is read once for all six columns. \throws as solve(b).
  std::array<VertexMatrix, 2> solve(const VertexMatrix& b, const VertexMatrix& c) const;

  /// Rows (and columns) of the matrix.
  Eigen::Index size() const noexcept { return static_cast<Eigen::Index>(factor_.inverse_diagonal.size()); }
  /// Where row `i` (0 ≤ i < size()) is eliminated in the factor's order: a permutation of
  /// the rows. Rows of a submatrix numbered by it make a good order for the submatrix as well.
  int32_t elimination_position(Eigen::Index i) const { return permuted_[static_cast<size_t>(i)]; }
  /// Stored entries of the strictly lower factor: its fill, which a solve's time follows.
  Eigen::Index factor_entries() const noexcept { return static_cast<Eigen::Index>(factor_.row.size()); }

  /// The strictly lower unit factor L, stored twice: compressed by column for the backward
  /// sweep and by row for the forward one, each a gather; and D⁻¹.
  struct Factor {
    std::vector<int32_t> column_start, row;  ///< by column: rows of column j at [column_start[j], column_start[j+1])
    std::vector<double> column_value;
    std::vector<int32_t> row_start, column;  ///< by row, columns ascending
    std::vector<double> row_value;
    std::vector<double> inverse_diagonal;
  };

 private:
  /// \throws std::invalid_argument unless b.rows() == size().
  void check_rows(const VertexMatrix& b) const;

  std::vector<int32_t> permuted_;  ///< position in the factor's order of each row of b
  Factor factor_;
};

/// a⁻¹ b for one right-hand side block: SparseLdlt(a, ordering).solve(b). Throws as those do.
VertexMatrix solve_spd(const Eigen::SparseMatrix<double>& a, const VertexMatrix& b,
                       SparseLdlt::Ordering ordering = SparseLdlt::Ordering::amd);

}  // namespace msk::geometry
