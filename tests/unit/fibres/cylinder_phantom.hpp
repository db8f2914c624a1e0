#pragma once
// A closed, capped, outward-oriented cylinder about the z axis from z = 0 to z = length, for the
// fibres unit tests: `rings` rings of `segments` vertices (optionally every other ring turned by
// half a segment) and a centre vertex on each cap.
#include <geometry/triangle_mesh.hpp>
#include <model/patient_model.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

namespace msk::test_data {

struct Cylinder {
  geometry::TriangleMesh mesh;
  std::vector<Eigen::Index> bottom, top;  ///< the z = 0 and z = length vertices (ring + centre)
  double radius = 0, length = 0;
  int segments = 0, rings = 0;
  Eigen::Index ring_vertex(int ring, int j) const { return ring * segments + (j % segments); }
};

/// `profile(angle)` scales the radius around the axis (1 everywhere: a circular cylinder; a
/// star-shaped profile gives a concave cross-section whose caps still fan from the centre).
inline Cylinder make_cylinder(double radius, double length, int segments, int rings, bool staggered,
                              double (*profile)(double) = nullptr) {
  Cylinder c{.radius = radius, .length = length, .segments = segments, .rings = rings};
  const Eigen::Index n = Eigen::Index(segments) * rings;
  c.mesh.vertices.resize(n + 2, 3);
  for (int k = 0; k < rings; ++k)
    for (int j = 0; j < segments; ++j) {
      const double a = 2 * std::numbers::pi * (j + (staggered && k % 2 == 1 ? 0.5 : 0.0)) / segments;
      const double r = radius * (profile != nullptr ? profile(a) : 1.0);
      c.mesh.vertices.row(c.ring_vertex(k, j)) << r * std::cos(a), r * std::sin(a), length * k / (rings - 1);
    }
  const Eigen::Index c0 = n, c1 = n + 1;
  c.mesh.vertices.row(c0) << 0, 0, 0;
  c.mesh.vertices.row(c1) << 0, 0, length;
  std::vector<Eigen::Vector3i> t;
  for (int k = 0; k + 1 < rings; ++k)
    for (int j = 0; j < segments; ++j) {
      const auto a0 = int(c.ring_vertex(k, j)), a1 = int(c.ring_vertex(k, j + 1));
      const auto b0 = int(c.ring_vertex(k + 1, j)), b1 = int(c.ring_vertex(k + 1, j + 1));
      if (staggered && k % 2 == 0) {  // ring k + 1 turned by +half a segment
        t.emplace_back(a0, a1, b0);
        t.emplace_back(b0, a1, b1);
      } else {  // ring k + 1 at the same angles (or turned back)
        t.emplace_back(a0, a1, b1);
        t.emplace_back(a0, b1, b0);
      }
    }
  for (int j = 0; j < segments; ++j) {
    t.emplace_back(int(c0), int(c.ring_vertex(0, j + 1)), int(c.ring_vertex(0, j)));
    t.emplace_back(int(c1), int(c.ring_vertex(rings - 1, j)), int(c.ring_vertex(rings - 1, j + 1)));
    c.bottom.push_back(c.ring_vertex(0, j));
    c.top.push_back(c.ring_vertex(rings - 1, j));
  }
  c.bottom.push_back(c0);
  c.top.push_back(c1);
  c.mesh.triangles.resize(Eigen::Index(t.size()), 3);
  for (size_t i = 0; i < t.size(); ++i) c.mesh.triangles.row(Eigen::Index(i)) = t[i].transpose().cast<int32_t>();
  return c;
}

/// A dense cloud of points on the cap z = `z` of a cylinder of `radius` about the z axis (a 1 mm
/// grid inside the radius), as an attachment area.
inline std::vector<model::Landmark> cap_area(double radius, double z) {
  std::vector<model::Landmark> area;
  for (double x = -radius; x <= radius; x += 0.001)
    for (double y = -radius; y <= radius; y += 0.001)
      if (x * x + y * y < radius * radius) area.push_back({.name = "cap", .position = {x, y, z}});
  return area;
}

/// The distinct neighbours of every vertex through the triangles' edges.
inline std::vector<std::vector<Eigen::Index>> vertex_neighbours(const geometry::TriangleMesh& mesh) {
  std::vector<std::vector<Eigen::Index>> out(size_t(mesh.vertex_count()));
  for (Eigen::Index f = 0; f < mesh.triangle_count(); ++f)
    for (int k = 0; k < 3; ++k) {
      const Eigen::Index a = mesh.triangles(f, k), b = mesh.triangles(f, (k + 1) % 3);
      out[size_t(a)].push_back(b);
      out[size_t(b)].push_back(a);
    }
  for (auto& v : out) {
    std::sort(v.begin(), v.end());
    v.erase(std::unique(v.begin(), v.end()), v.end());
  }
  return out;
}

/// The largest violation of the discrete maximum principle: over vertices not in `fixed`
/// (sorted), how far the value leaves [min, max] of its neighbours (0 when it holds).
inline double max_principle_violation(const geometry::TriangleMesh& mesh, const Eigen::VectorXd& field,
                                      const std::vector<Eigen::Index>& fixed) {
  const auto nb = vertex_neighbours(mesh);
  double worst = 0;
  for (Eigen::Index v = 0; v < mesh.vertex_count(); ++v) {
    if (std::binary_search(fixed.begin(), fixed.end(), v) || nb[size_t(v)].empty()) continue;
    double lo = field(nb[size_t(v)][0]), hi = lo;
    for (const Eigen::Index w : nb[size_t(v)]) lo = std::min(lo, field(w)), hi = std::max(hi, field(w));
    worst = std::max({worst, lo - field(v), field(v) - hi});
  }
  return worst;
}

}  // namespace msk::test_data
