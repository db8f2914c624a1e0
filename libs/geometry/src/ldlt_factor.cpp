// Up-looking sparse LDLᵀ: the elimination tree and column counts in one pass over the rows,
// then each row of L by a sparse triangular solve over the row's reach in that tree.
#include "ldlt_factor.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace msk::geometry::detail {
namespace {

/// The elimination tree (parent per column, −1 at a root) and the entries of each column of
/// the strictly lower L: row k of L is non-zero where the paths from row k's columns up the
/// tree, cut at the first node already met for k, pass.
void eliminate_symbolically(const LowerRows& c, std::vector<int32_t>& parent, std::vector<int32_t>& count) {
  const int32_t n = c.size();
  parent.assign(static_cast<size_t>(n), -1);
  count.assign(static_cast<size_t>(n), 0);
  std::vector<int32_t> seen(static_cast<size_t>(n), -1);
  for (int32_t k = 0; k < n; ++k) {
    seen[static_cast<size_t>(k)] = k;
    for (int32_t p = c.start[static_cast<size_t>(k)]; p < c.start[static_cast<size_t>(k) + 1]; ++p)
      for (int32_t i = c.column[static_cast<size_t>(p)]; seen[static_cast<size_t>(i)] != k;
           i = parent[static_cast<size_t>(i)]) {
        if (parent[static_cast<size_t>(i)] < 0) parent[static_cast<size_t>(i)] = k;
        ++count[static_cast<size_t>(i)];
        seen[static_cast<size_t>(i)] = k;
      }
  }
}

/// L by rows from L by columns: walking the columns in order fills each row's columns ascending.
void add_rows(SparseLdlt::Factor& f, int32_t n) {
  f.row_start.assign(static_cast<size_t>(n) + 1, 0);
  for (const int32_t r : f.row) ++f.row_start[static_cast<size_t>(r) + 1];
  for (size_t i = 0; i < static_cast<size_t>(n); ++i) f.row_start[i + 1] += f.row_start[i];
  std::vector<int32_t> next(f.row_start.begin(), f.row_start.end() - 1);
  f.column.resize(f.row.size());
  f.row_value.resize(f.row.size());
  for (int32_t j = 0; j < n; ++j)
    for (int32_t k = f.column_start[static_cast<size_t>(j)]; k < f.column_start[static_cast<size_t>(j) + 1]; ++k) {
      const auto at = static_cast<size_t>(next[static_cast<size_t>(f.row[static_cast<size_t>(k)])]++);
      f.column[at] = j;
      f.row_value[at] = f.column_value[static_cast<size_t>(k)];
    }
}

}  // namespace

void factorise_up_looking(const LowerRows& c, SparseLdlt::Factor& f) {
  const int32_t n = c.size();
  const auto un = static_cast<size_t>(n);
  std::vector<int32_t> parent, count;
  eliminate_symbolically(c, parent, count);
  f.column_start.assign(un + 1, 0);
  for (size_t j = 0; j < un; ++j) f.column_start[j + 1] = f.column_start[j] + count[j];
  f.row.resize(static_cast<size_t>(f.column_start[un]));
  f.column_value.resize(f.row.size());
  f.inverse_diagonal.resize(un);

  std::vector<double> y(un, 0.0), d(un, 0.0);
  std::vector<int32_t> seen(un, -1), reach(un), filled(f.column_start.begin(), f.column_start.end() - 1);
  for (int32_t k = 0; k < n; ++k) {
    // Row k of c scattered into y; its reach in the tree stacked at reach[top..n) so that every
    // column comes after those below it that it depends on.
    int32_t top = n;
    seen[static_cast<size_t>(k)] = k;
    for (int32_t p = c.start[static_cast<size_t>(k)]; p < c.start[static_cast<size_t>(k) + 1]; ++p) {
      int32_t i = c.column[static_cast<size_t>(p)];
      y[static_cast<size_t>(i)] += c.value[static_cast<size_t>(p)];
      int32_t length = 0;
      for (; seen[static_cast<size_t>(i)] != k; i = parent[static_cast<size_t>(i)]) {
        reach[static_cast<size_t>(length++)] = i;
        seen[static_cast<size_t>(i)] = k;
      }
      while (length > 0) reach[static_cast<size_t>(--top)] = reach[static_cast<size_t>(--length)];
    }
    double pivot = y[static_cast<size_t>(k)];
    y[static_cast<size_t>(k)] = 0;
    for (int32_t t = top; t < n; ++t) {
      const auto i = static_cast<size_t>(reach[static_cast<size_t>(t)]);
      const double yi = y[i];
      y[i] = 0;
      for (int32_t p = f.column_start[i]; p < filled[i]; ++p)
        y[static_cast<size_t>(f.row[static_cast<size_t>(p)])] -= f.column_value[static_cast<size_t>(p)] * yi;
      const double l = yi / d[i];
      pivot -= l * yi;
      f.row[static_cast<size_t>(filled[i])] = k;
      f.column_value[static_cast<size_t>(filled[i]++)] = l;
    }
    if (!(pivot > 0) || !std::isfinite(pivot))
      throw std::runtime_error("SparseLdlt: the factorisation of the " + std::to_string(n) +
                               "-row system failed at row " + std::to_string(k) + " (not positive definite)");
    d[static_cast<size_t>(k)] = pivot;
    f.inverse_diagonal[static_cast<size_t>(k)] = 1 / pivot;
  }
  add_rows(f, n);
}

}  // namespace msk::geometry::detail
