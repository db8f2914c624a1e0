#include <geometry/repair.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <numeric>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace msk::geometry {
namespace {

using Key = std::array<int64_t, 3>;

struct KeyHash {
  size_t operator()(const Key& k) const noexcept {
    uint64_t h = 1469598103934665603ull;
    for (int64_t v : k) h = (h ^ static_cast<uint64_t>(v)) * 1099511628211ull;
    return static_cast<size_t>(h);
  }
};

/// The bit pattern of a coordinate, with -0.0 folded onto +0.0 so they compare equal.
int64_t exact_bits(double x) {
  const double folded = x + 0.0;
  int64_t bits = 0;
  static_assert(sizeof bits == sizeof folded);
  std::memcpy(&bits, &folded, sizeof bits);
  return bits;
}

/// Maps every vertex onto the first vertex (by index) with exactly the same coordinates.
std::vector<int32_t> merge_exact(const VertexMatrix& v) {
  std::unordered_map<Key, int32_t, KeyHash> first;
  first.reserve(static_cast<size_t>(v.rows()));
  std::vector<int32_t> map(static_cast<size_t>(v.rows()));
  for (Eigen::Index i = 0; i < v.rows(); ++i) {
    const Key key{exact_bits(v(i, 0)), exact_bits(v(i, 1)), exact_bits(v(i, 2))};
    map[static_cast<size_t>(i)] = first.try_emplace(key, static_cast<int32_t>(i)).first->second;
  }
  return map;
}

/// Maps every vertex onto the lowest-index earlier representative within `tolerance` (a grid of
/// cells `tolerance` wide, searching the 27 neighbouring cells), or onto itself.
std::vector<int32_t> merge_within(const VertexMatrix& v, double tolerance) {
  const Eigen::RowVector3d low = v.colwise().minCoeff();
  std::unordered_map<Key, std::vector<int32_t>, KeyHash> cells;
  cells.reserve(static_cast<size_t>(v.rows()));
  std::vector<int32_t> map(static_cast<size_t>(v.rows()));
  const double tolerance2 = tolerance * tolerance;
  for (Eigen::Index i = 0; i < v.rows(); ++i) {
    Key cell{};
    for (int k = 0; k < 3; ++k) cell[k] = static_cast<int64_t>(std::floor((v(i, k) - low[k]) / tolerance));
    int32_t best = static_cast<int32_t>(i);
    for (int64_t dx = -1; dx <= 1; ++dx)
      for (int64_t dy = -1; dy <= 1; ++dy)
        for (int64_t dz = -1; dz <= 1; ++dz) {
          const auto it = cells.find(Key{cell[0] + dx, cell[1] + dy, cell[2] + dz});
          if (it == cells.end()) continue;
          for (int32_t r : it->second)
            if (r < best && (v.row(r) - v.row(i)).squaredNorm() <= tolerance2) best = r;
        }
    map[static_cast<size_t>(i)] = best;
    if (best == static_cast<int32_t>(i)) cells[cell].push_back(best);
  }
  return map;
}

bool zero_area(const VertexMatrix& v, int32_t a, int32_t b, int32_t c) {
  const Eigen::Vector3d u = (v.row(b) - v.row(a)).transpose();
  const Eigen::Vector3d w = (v.row(c) - v.row(a)).transpose();
  return (u.cross(w).array() == 0.0).all();
}

/// +1 if (a, b, c) is an even permutation of its sorted indices, -1 otherwise.
int orientation_sign(int32_t a, int32_t b, int32_t c) {
  const int inversions = (a > b) + (a > c) + (b > c);
  return inversions % 2 == 0 ? 1 : -1;
}

/// Per vertex set, cancels opposite pairs and drops extra copies as the options say; clears
/// `keep` for every triangle dropped and counts them in `report`.
void drop_copies(const TriangleMatrix& t, const RepairOptions& options, std::vector<char>& keep,
                 RepairReport& report) {
  std::vector<Key> keys(static_cast<size_t>(t.rows()));
  std::vector<int32_t> order;
  for (Eigen::Index i = 0; i < t.rows(); ++i) {
    if (!keep[static_cast<size_t>(i)]) continue;
    Key k{t(i, 0), t(i, 1), t(i, 2)};
    std::sort(k.begin(), k.end());
    keys[static_cast<size_t>(i)] = k;
    order.push_back(static_cast<int32_t>(i));
  }
  std::stable_sort(order.begin(), order.end(), [&](int32_t x, int32_t y) { return keys[x] < keys[y]; });
  std::vector<int32_t> plus, minus;
  for (size_t begin = 0; begin < order.size();) {
    size_t end = begin + 1;
    while (end < order.size() && keys[order[end]] == keys[order[begin]]) ++end;
    if (end - begin > 1) {
      plus.clear();
      minus.clear();
      for (size_t j = begin; j < end; ++j) {
        const int32_t i = order[j];
        (orientation_sign(t(i, 0), t(i, 1), t(i, 2)) > 0 ? plus : minus).push_back(i);
      }
      size_t keep_plus = plus.size(), keep_minus = minus.size();
      if (options.drop_opposite_pairs) {
        const size_t cancelled = std::min(keep_plus, keep_minus);
        report.opposite_pairs += static_cast<int64_t>(cancelled);
        keep_plus -= cancelled;
        keep_minus -= cancelled;
      }
      if (options.drop_duplicates) {
        for (size_t* kept : {&keep_plus, &keep_minus})
          if (*kept > 1) {
            report.duplicate_triangles += static_cast<int64_t>(*kept - 1);
            *kept = 1;
          }
      }
      for (size_t j = keep_plus; j < plus.size(); ++j) keep[plus[j]] = 0;
      for (size_t j = keep_minus; j < minus.size(); ++j) keep[minus[j]] = 0;
    }
    begin = end;
  }
}

}  // namespace

RepairReport repair(TriangleMesh& mesh, const RepairOptions& options) {
  mesh.check();
  if (!std::isfinite(options.merge_tolerance_relative) || options.merge_tolerance_relative < 0)
    throw std::invalid_argument("repair: merge_tolerance_relative must be finite and >= 0, got " +
                                std::to_string(options.merge_tolerance_relative));
  RepairReport report;
  const VertexMatrix& v = mesh.vertices;
  const auto n_vertices = static_cast<size_t>(v.rows());

  std::vector<int32_t> representative(n_vertices);
  std::iota(representative.begin(), representative.end(), 0);
  if (options.merge_vertices && n_vertices > 0) {
    const double diagonal = (v.colwise().maxCoeff() - v.colwise().minCoeff()).norm();
    const double tolerance = options.merge_tolerance_relative * diagonal;
    representative = options.merge_tolerance_relative < 1e-15 || !(tolerance > 0) ? merge_exact(v)
                                                                                  : merge_within(v, tolerance);
    for (size_t i = 0; i < n_vertices; ++i) report.merged_vertices += representative[i] != static_cast<int32_t>(i);
  }

  TriangleMatrix t(mesh.triangles.rows(), 3);
  for (Eigen::Index i = 0; i < t.rows(); ++i)
    for (int k = 0; k < 3; ++k) t(i, k) = representative[static_cast<size_t>(mesh.triangles(i, k))];

  std::vector<char> keep(static_cast<size_t>(t.rows()), 1);
  for (Eigen::Index i = 0; i < t.rows(); ++i) {
    const int32_t a = t(i, 0), b = t(i, 1), c = t(i, 2);
    if (a == b || b == c || a == c) {
      if (options.drop_repeated_index) {
        keep[static_cast<size_t>(i)] = 0;
        ++report.repeated_index_triangles;
      }
    } else if (options.drop_zero_area && zero_area(v, a, b, c)) {
      keep[static_cast<size_t>(i)] = 0;
      ++report.zero_area_triangles;
    }
  }
  if (options.drop_duplicates || options.drop_opposite_pairs) drop_copies(t, options, keep, report);

  // Vertices that survive: representatives (all of them, or only the referenced ones).
  std::vector<char> used(n_vertices, 0);
  if (options.drop_unreferenced) {
    for (Eigen::Index i = 0; i < t.rows(); ++i)
      if (keep[static_cast<size_t>(i)])
        for (int k = 0; k < 3; ++k) used[static_cast<size_t>(t(i, k))] = 1;
  } else {
    for (size_t i = 0; i < n_vertices; ++i) used[i] = representative[i] == static_cast<int32_t>(i);
  }
  std::vector<int32_t> new_index(n_vertices, -1);
  int32_t next = 0;
  for (size_t i = 0; i < n_vertices; ++i)
    if (used[i]) new_index[i] = next++;
  report.unreferenced_vertices = static_cast<int64_t>(n_vertices) - report.merged_vertices - next;

  VertexMatrix vertices(next, 3);
  for (size_t i = 0; i < n_vertices; ++i)
    if (used[i]) vertices.row(new_index[i]) = v.row(static_cast<Eigen::Index>(i));
  report.vertex_map.resize(n_vertices);
  for (size_t i = 0; i < n_vertices; ++i) report.vertex_map[i] = new_index[static_cast<size_t>(representative[i])];

  for (Eigen::Index i = 0; i < t.rows(); ++i)
    if (keep[static_cast<size_t>(i)]) report.kept_triangles.push_back(static_cast<int32_t>(i));
  TriangleMatrix triangles(static_cast<Eigen::Index>(report.kept_triangles.size()), 3);
  for (Eigen::Index j = 0; j < triangles.rows(); ++j)
    for (int k = 0; k < 3; ++k)
      triangles(j, k) = new_index[static_cast<size_t>(t(report.kept_triangles[static_cast<size_t>(j)], k))];

  mesh.vertices = std::move(vertices);
  mesh.triangles = std::move(triangles);
  return report;
}

}  // namespace msk::geometry
