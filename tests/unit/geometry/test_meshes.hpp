#pragma once
// Synthetic meshes with known figures, shared by the geometry unit tests.
#include <geometry/triangle_mesh.hpp>

#include <cmath>
#include <numbers>
#include <vector>

namespace msk::geometry::test {

inline TriangleMesh make_mesh(const std::vector<Eigen::Vector3d>& v, const std::vector<Eigen::Vector3i>& t) {
  TriangleMesh m;
  m.vertices.resize(static_cast<Eigen::Index>(v.size()), 3);
  for (size_t i = 0; i < v.size(); ++i) m.vertices.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
  m.triangles.resize(static_cast<Eigen::Index>(t.size()), 3);
  for (size_t i = 0; i < t.size(); ++i) m.triangles.row(static_cast<Eigen::Index>(i)) = t[i].transpose();
  return m;
}

/// Appends `b` to `a` (indices of b shifted).
inline TriangleMesh join(const TriangleMesh& a, const TriangleMesh& b) {
  TriangleMesh m;
  m.vertices.resize(a.vertex_count() + b.vertex_count(), 3);
  m.vertices << a.vertices, b.vertices;
  m.triangles.resize(a.triangle_count() + b.triangle_count(), 3);
  m.triangles << a.triangles, (b.triangles.array() + static_cast<int32_t>(a.vertex_count())).matrix();
  return m;
}

/// The unit cube [0, 1]^3 scaled by `size` and moved by `offset`: 8 vertices, 12 triangles,
/// outward oriented. Vertex i has coordinates (i & 1, (i >> 1) & 1, (i >> 2) & 1).
inline TriangleMesh cube(double size = 1.0, const Eigen::Vector3d& offset = Eigen::Vector3d::Zero()) {
  std::vector<Eigen::Vector3d> v;
  for (int i = 0; i < 8; ++i) v.push_back(offset + size * Eigen::Vector3d(i & 1, (i >> 1) & 1, (i >> 2) & 1));
  return make_mesh(v, {{0, 2, 3}, {0, 3, 1},    // z = 0
                       {4, 5, 7}, {4, 7, 6},    // z = 1
                       {0, 1, 5}, {0, 5, 4},    // y = 0
                       {2, 6, 7}, {2, 7, 3},    // y = 1
                       {0, 4, 6}, {0, 6, 2},    // x = 0
                       {1, 3, 7}, {1, 7, 5}});  // x = 1
}

/// The corner tetrahedron (0,0,0), (1,0,0), (0,1,0), (0,0,1), outward oriented.
inline TriangleMesh tetrahedron() {
  return make_mesh({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3}});
}

/// A polyhedral torus around the z axis (tube centre radius R, tube radius r): `around` x `tube`
/// vertices, 2 * around * tube triangles, outward oriented, genus 1. Vertex (i, j) is at angle
/// 2 pi i / around about z and 2 pi j / tube about the tube centre; ring j = 0 is the outer equator.
inline TriangleMesh torus(double R = 2.0, double r = 1.0, int around = 16, int tube = 8) {
  std::vector<Eigen::Vector3d> v;
  std::vector<Eigen::Vector3i> t;
  const double two_pi = 2 * std::numbers::pi;
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < tube; ++j) {
      const double u = two_pi * i / around, w = two_pi * j / tube;
      v.emplace_back((R + r * std::cos(w)) * std::cos(u), (R + r * std::cos(w)) * std::sin(u), r * std::sin(w));
    }
  const auto id = [&](int i, int j) { return ((i % around) * tube) + (j % tube); };
  for (int i = 0; i < around; ++i)
    for (int j = 0; j < tube; ++j) {
      t.emplace_back(id(i, j), id(i + 1, j), id(i + 1, j + 1));
      t.emplace_back(id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  return make_mesh(v, t);
}

/// The cube with an LHDL-style zero-volume flap on its edge (0, 3): two coincident vertices
/// 8 and 9 at (0.5, 0.5, -0.25), two zero-area triangles on them and two triangles that become
/// a coincident opposite pair once 9 is merged into 8. 10 vertices, 16 triangles.
inline TriangleMesh cube_with_flap() {
  TriangleMesh c = cube();
  TriangleMesh m;
  m.vertices.resize(10, 3);
  m.vertices << c.vertices, 0.5, 0.5, -0.25, 0.5, 0.5, -0.25;
  m.triangles.resize(16, 3);
  m.triangles << c.triangles, 0, 9, 8, 8, 3, 0, 8, 9, 3, 0, 3, 9;
  return m;
}

}  // namespace msk::geometry::test
