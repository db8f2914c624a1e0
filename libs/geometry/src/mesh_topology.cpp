#include "mesh_topology.hpp"

#include <algorithm>
#include <array>
#include <numeric>
#include <vector>

namespace msk::geometry::detail {
namespace {

/// One side of an edge as a triangle traverses it: `lo` < `hi`, `forward` when the triangle goes
/// from lo to hi.
struct HalfEdge {
  int32_t lo, hi, triangle;
  bool forward;
};

bool proper(const TriangleMatrix& t, Eigen::Index i) {
  return t(i, 0) != t(i, 1) && t(i, 1) != t(i, 2) && t(i, 0) != t(i, 2);
}

/// The half-edges of the proper triangles, sorted by undirected edge.
std::vector<HalfEdge> sorted_half_edges(const TriangleMesh& mesh) {
  const TriangleMatrix& t = mesh.triangles;
  std::vector<HalfEdge> edges;
  edges.reserve(static_cast<size_t>(3 * t.rows()));
  for (Eigen::Index i = 0; i < t.rows(); ++i) {
    if (!proper(t, i)) continue;
    for (int k = 0; k < 3; ++k) {
      const int32_t a = t(i, k), b = t(i, (k + 1) % 3);
      edges.push_back({std::min(a, b), std::max(a, b), static_cast<int32_t>(i), a < b});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const HalfEdge& x, const HalfEdge& y) {
    return x.lo != y.lo ? x.lo < y.lo : x.hi != y.hi ? x.hi < y.hi : x.triangle < y.triangle;
  });
  return edges;
}

/// Union-find with path halving.
class DisjointSets {
 public:
  explicit DisjointSets(size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), size_t{0}); }
  size_t find(size_t x) {
    while (parent_[x] != x) x = parent_[x] = parent_[parent_[x]];
    return x;
  }
  void unite(size_t x, size_t y) {
    x = find(x);
    y = find(y);
    if (x != y) parent_[std::max(x, y)] = std::min(x, y);
  }

 private:
  std::vector<size_t> parent_;
};

/// The corner id (3 * triangle + position) of vertex `v` in triangle `i`.
size_t corner(const TriangleMatrix& t, int32_t i, int32_t v) {
  const int k = t(i, 0) == v ? 0 : t(i, 1) == v ? 1 : 2;
  return 3 * static_cast<size_t>(i) + static_cast<size_t>(k);
}

int64_t count_duplicates(const TriangleMatrix& t) {
  std::vector<std::array<int32_t, 3>> keys;
  keys.reserve(static_cast<size_t>(t.rows()));
  for (Eigen::Index i = 0; i < t.rows(); ++i) {
    if (!proper(t, i)) continue;
    std::array<int32_t, 3> k{t(i, 0), t(i, 1), t(i, 2)};
    std::sort(k.begin(), k.end());
    keys.push_back(k);
  }
  std::sort(keys.begin(), keys.end());
  int64_t duplicates = 0;
  for (size_t i = 1; i < keys.size(); ++i) duplicates += keys[i] == keys[i - 1];
  return duplicates;
}

}  // namespace

void analyse_topology(const TriangleMesh& mesh, MeshReport& report) {
  const TriangleMatrix& t = mesh.triangles;
  const auto n_vertices = static_cast<size_t>(mesh.vertices.rows());
  report.vertex_count = mesh.vertex_count();
  report.triangle_count = mesh.triangle_count();

  std::vector<char> referenced(n_vertices, 0);
  DisjointSets pieces(n_vertices);
  int64_t faces = 0;
  for (Eigen::Index i = 0; i < t.rows(); ++i) {
    for (int k = 0; k < 3; ++k) referenced[static_cast<size_t>(t(i, k))] = 1;
    if (!proper(t, i)) {
      ++report.repeated_index_triangle_count;
      continue;
    }
    ++faces;
    pieces.unite(static_cast<size_t>(t(i, 0)), static_cast<size_t>(t(i, 1)));
    pieces.unite(static_cast<size_t>(t(i, 0)), static_cast<size_t>(t(i, 2)));
  }
  int64_t used_vertices = 0;
  for (size_t v = 0; v < n_vertices; ++v) {
    if (!referenced[v]) continue;
    ++used_vertices;
    report.connected_components += pieces.find(v) == v;
  }
  report.unreferenced_vertex_count = static_cast<int64_t>(n_vertices) - used_vertices;
  report.duplicate_triangle_count = count_duplicates(t);

  // Edges, and the fans around each vertex (corners joined across two-triangle edges).
  const std::vector<HalfEdge> edges = sorted_half_edges(mesh);
  DisjointSets fans(3 * static_cast<size_t>(t.rows()));
  for (size_t begin = 0; begin < edges.size();) {
    size_t end = begin + 1;
    while (end < edges.size() && edges[end].lo == edges[begin].lo && edges[end].hi == edges[begin].hi) ++end;
    ++report.edge_count;
    const size_t uses = end - begin;
    if (uses == 1) {
      ++report.boundary_edge_count;
    } else if (uses > 2) {
      ++report.non_manifold_edge_count;
    } else {
      const HalfEdge& e = edges[begin];
      const HalfEdge& f = edges[begin + 1];
      report.inconsistent_edge_count += e.forward == f.forward;
      fans.unite(corner(t, e.triangle, e.lo), corner(t, f.triangle, e.lo));
      fans.unite(corner(t, e.triangle, e.hi), corner(t, f.triangle, e.hi));
    }
    begin = end;
  }
  std::vector<std::pair<int32_t, size_t>> vertex_fans;
  for (Eigen::Index i = 0; i < t.rows(); ++i) {
    if (!proper(t, i)) continue;
    for (int k = 0; k < 3; ++k) {
      const size_t c = 3 * static_cast<size_t>(i) + static_cast<size_t>(k);
      vertex_fans.emplace_back(t(i, k), fans.find(c));
    }
  }
  std::sort(vertex_fans.begin(), vertex_fans.end());
  vertex_fans.erase(std::unique(vertex_fans.begin(), vertex_fans.end()), vertex_fans.end());
  for (size_t i = 1; i < vertex_fans.size(); ++i)
    if (vertex_fans[i].first == vertex_fans[i - 1].first &&
        (i < 2 || vertex_fans[i - 2].first != vertex_fans[i].first))
      ++report.non_manifold_vertex_count;

  report.euler_characteristic = used_vertices - report.edge_count + faces;
  report.closed = faces > 0 && report.boundary_edge_count == 0;
  report.two_manifold = report.repeated_index_triangle_count == 0 && report.non_manifold_edge_count == 0 &&
                        report.non_manifold_vertex_count == 0;
  report.consistently_oriented = report.inconsistent_edge_count == 0;
  report.genus.reset();
  const int64_t twice_genus = 2 * report.connected_components - report.euler_characteristic;
  if (report.closed && report.two_manifold && report.consistently_oriented && twice_genus >= 0 &&
      twice_genus % 2 == 0)
    report.genus = twice_genus / 2;
}

bool every_edge_even(const TriangleMesh& mesh) {
  const std::vector<HalfEdge> edges = sorted_half_edges(mesh);
  for (size_t begin = 0; begin < edges.size();) {
    size_t end = begin + 1;
    while (end < edges.size() && edges[end].lo == edges[begin].lo && edges[end].hi == edges[begin].hi) ++end;
    if ((end - begin) % 2 != 0) return false;
    begin = end;
  }
  return true;
}

}  // namespace msk::geometry::detail
