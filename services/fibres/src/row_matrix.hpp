#pragma once
// Small row-major sparse matrices built row by row (private to the library): a contour's
// samples as combinations of mesh vertices, a handful of entries per row over thousands of
// columns. Eigen's setFromTriplets builds a column-major copy and transposes it, which costs
// O(columns) per matrix; this costs O(entries). The result is what setFromTriplets gives for
// the same triplets in the same order: duplicates summed in that order, columns sorted,
// explicit zeros kept.
#include <Eigen/SparseCore>

#include <algorithm>
#include <vector>

namespace msk::fibres::detail {

using RowMatrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;

/// Collects the entries of consecutive rows; rows() of the result is the number of rows begun.
class RowMatrixBuilder {
 public:
  /// Precondition: columns > 0; every column added is in [0, columns).
  explicit RowMatrixBuilder(Eigen::Index columns) : columns_(columns) { start_.push_back(0); }

  /// Begins the next row (the first row too).
  void next_row() {
    if (open_) close_row();
    open_ = true;
  }
  /// Adds `value` at `column` of the current row (summed with an earlier entry there).
  void add(Eigen::Index column, double value) {
    for (size_t k = start_.back(); k < columns_of_.size(); ++k)
      if (columns_of_[k] == column) {
        values_[k] += value;
        return;
      }
    columns_of_.push_back(static_cast<int>(column));
    values_.push_back(value);
  }
  /// The matrix of the rows begun.
  RowMatrix build() {
    if (open_) close_row(), open_ = false;
    RowMatrix out(static_cast<Eigen::Index>(start_.size() - 1), columns_);
    out.resizeNonZeros(static_cast<Eigen::Index>(values_.size()));
    std::copy(start_.begin(), start_.end(), out.outerIndexPtr());
    std::copy(columns_of_.begin(), columns_of_.end(), out.innerIndexPtr());
    std::copy(values_.begin(), values_.end(), out.valuePtr());
    return out;
  }

 private:
  /// Sorts the current row's few entries by column (insertion sort: no duplicates remain).
  void close_row() {
    const size_t first = start_.back();
    for (size_t i = first + 1; i < columns_of_.size(); ++i)
      for (size_t k = i; k > first && columns_of_[k - 1] > columns_of_[k]; --k) {
        std::swap(columns_of_[k - 1], columns_of_[k]);
        std::swap(values_[k - 1], values_[k]);
      }
    start_.push_back(static_cast<int>(columns_of_.size()));
  }

  Eigen::Index columns_;
  bool open_ = false;
  std::vector<int> start_, columns_of_;
  std::vector<double> values_;
};

}  // namespace msk::fibres::detail
