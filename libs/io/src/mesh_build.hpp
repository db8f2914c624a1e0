#pragma once
// Accumulates vertices and polygons read from a file into a TriangleMesh. Indices handed to
// it are already checked by the reader (which knows the line or offset to report).
#include <geometry/triangle_mesh.hpp>

#include <cstdint>
#include <limits>
#include <span>
#include <vector>

namespace msk::io::meshio {

/// Largest vertex count a TriangleMesh can index.
inline constexpr uint64_t max_vertices = static_cast<uint64_t>(std::numeric_limits<int32_t>::max());

class MeshBuilder {
 public:
  void reserve_vertices(std::size_t n) { xyz_.reserve(3 * n); }
  void add_vertex(double x, double y, double z) {
    xyz_.push_back(x);
    xyz_.push_back(y);
    xyz_.push_back(z);
  }
  /// Appends x, y, z triples.
  void add_vertices(std::span<const double> xyz) { xyz_.insert(xyz_.end(), xyz.begin(), xyz.end()); }
  std::size_t vertex_count() const noexcept { return xyz_.size() / 3; }

  /// Fan-triangulates a polygon of already checked indices: (p0, pi, pi+1) for i = 1…n-2.
  /// Polygons of fewer than three corners add nothing. Returns the triangles added.
  template <class Index>
  std::size_t add_polygon(std::span<const Index> p) {
    if (p.size() < 3) return 0;
    for (std::size_t i = 1; i + 1 < p.size(); ++i) add_triangle(p[0], p[i], p[i + 1]);
    return p.size() - 2;
  }
  template <class Index>
  void add_triangle(Index a, Index b, Index c) {
    tris_.push_back(static_cast<int32_t>(a));
    tris_.push_back(static_cast<int32_t>(b));
    tris_.push_back(static_cast<int32_t>(c));
  }
  std::size_t triangle_count() const noexcept { return tris_.size() / 3; }

  /// The mesh, coordinates multiplied by `scale`.
  geometry::TriangleMesh finish(double scale) const;

 private:
  std::vector<double> xyz_;
  std::vector<int32_t> tris_;
};

}  // namespace msk::io::meshio
