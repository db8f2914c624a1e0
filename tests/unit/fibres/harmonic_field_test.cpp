// The harmonic field and the attachment vertices on cylinder phantoms (an acute and a very
// obtuse triangulation): linear in z, the discrete maximum principle, and bad input.
#include <fibres/attachment.hpp>
#include <fibres/harmonic_field.hpp>
#include <geometry/validation.hpp>

#include <gtest/gtest.h>

#include "fibres/cylinder_phantom.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

namespace {

using namespace msk;
using test_data::Cylinder;
using test_data::make_cylinder;

/// The 2 cm × 20 cm cylinder of the brief (24 segments, 40 staggered rings: acute triangles).
Cylinder acute() { return make_cylinder(0.02, 0.2, 24, 40, true); }
/// 12 segments and 200 staggered rings: isosceles triangles with a ~160° apex, so the cotangent
/// weights of the ring edges are strongly negative and must be clamped.
Cylinder obtuse() { return make_cylinder(0.02, 0.2, 12, 200, true); }

template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "(no std::invalid_argument)";
}

TEST(Cylinder, IsAClosedOutwardManifold) {
  for (const auto& c : {acute(), obtuse()}) {
    const auto r = geometry::validate(c.mesh, {.self_intersections = false});
    EXPECT_TRUE(r.closed && r.two_manifold && r.outward_oriented) << geometry::to_text(r);
  }
}

TEST(HarmonicField, LinearInZOnTheCylinderSide) {
  for (const auto& c : {acute(), obtuse()}) {
    const fibres::HarmonicFieldSolver solver(c.mesh, c.bottom, c.top);
    const Eigen::VectorXd u = solver.solve();
    ASSERT_EQ(u.size(), c.mesh.vertex_count());
    EXPECT_EQ(solver.free_vertex_count(), c.mesh.vertex_count() - 2 * (c.segments + 1));
    double worst = 0;
    for (int k = 0; k < c.rings; ++k)
      for (int j = 0; j < c.segments; ++j) {
        const Eigen::Index v = c.ring_vertex(k, j);
        worst = std::max(worst, std::abs(u(v) - c.mesh.vertices(v, 2) / c.length));
      }
    std::printf("%d x %d cylinder: max |u - z/L| = %.2e, %ld clamped edges\n", c.segments, c.rings, worst,
                long(solver.clamped_edge_count()));
    EXPECT_LE(worst, 1e-9);
    for (const Eigen::Index v : c.bottom) EXPECT_EQ(u(v), 0.0);
    for (const Eigen::Index v : c.top) EXPECT_EQ(u(v), 1.0);
    // The solver re-solves with other fixed values by back-substitution; the field is affine in them.
    const Eigen::VectorXd w = solver.solve(2.0, -1.0);
    EXPECT_LE((w - (2.0 - 3.0 * u.array()).matrix()).cwiseAbs().maxCoeff(), 1e-9);
  }
  EXPECT_GT(fibres::HarmonicFieldSolver(obtuse().mesh, obtuse().bottom, obtuse().top).clamped_edge_count(), 0);
}

TEST(HarmonicField, DiscreteMaximumPrincipleOnAnObtuseSkewedCylinder) {
  // Shear and bulge the obtuse cylinder so the field is no longer linear and the principle matters.
  for (auto c : {acute(), obtuse()}) {
    for (Eigen::Index v = 0; v < c.mesh.vertex_count(); ++v) {
      const double z = c.mesh.vertices(v, 2), s = 1 + 0.8 * std::sin(3.14159 * z / c.length);
      c.mesh.vertices(v, 0) = s * c.mesh.vertices(v, 0) + 0.3 * z;
      c.mesh.vertices(v, 1) *= s;
    }
    std::vector<Eigen::Index> fixed = c.bottom;
    fixed.insert(fixed.end(), c.top.begin(), c.top.end());
    std::sort(fixed.begin(), fixed.end());
    const Eigen::VectorXd u = fibres::harmonic_field(c.mesh, c.bottom, c.top);
    EXPECT_GE(u.minCoeff(), 0.0);
    EXPECT_LE(u.maxCoeff(), 1.0);
    EXPECT_LE(test_data::max_principle_violation(c.mesh, u, fixed), 1e-12);
  }
}

TEST(HarmonicField, MalformedInputThrows) {
  const auto c = acute();
  geometry::TriangleMesh open = c.mesh;
  open.triangles.conservativeResize(open.triangle_count() - 1, 3);  // drop one top-cap triangle
  EXPECT_NE(message_of([&] { fibres::harmonic_field(open, c.bottom, c.top); }).find("open"), std::string::npos);
  EXPECT_NE(message_of([&] { fibres::harmonic_field(c.mesh, {}, c.top); }).find("origin"), std::string::npos);
  EXPECT_NE(message_of([&] { fibres::harmonic_field(c.mesh, c.bottom, {}); }).find("insertion"), std::string::npos);
  std::vector<Eigen::Index> overlapping = c.top;
  overlapping.insert(overlapping.end(), {c.bottom[0], c.bottom[1]});
  EXPECT_NE(message_of([&] { fibres::harmonic_field(c.mesh, c.bottom, overlapping); }).find("2 shared"),
            std::string::npos);
  EXPECT_NE(message_of([&] { fibres::harmonic_field(c.mesh, {-1}, c.top); }).find("out of range"), std::string::npos);
  EXPECT_NE(message_of([&] { fibres::harmonic_field(c.mesh, c.bottom, {c.mesh.vertex_count()}); }).find("out of range"),
            std::string::npos);

  // A second cylinder beside the first touches neither set: the field is undefined there.
  geometry::TriangleMesh two = c.mesh;
  const Eigen::Index n = c.mesh.vertex_count();
  two.vertices.conservativeResize(2 * n, 3);
  two.vertices.bottomRows(n) = c.mesh.vertices.rowwise() + Eigen::RowVector3d(1, 0, 0);
  two.triangles.conservativeResize(2 * c.mesh.triangle_count(), 3);
  two.triangles.bottomRows(c.mesh.triangle_count()) = c.mesh.triangles.array() + int32_t(n);
  const auto lonely = message_of([&] { fibres::harmonic_field(two, c.bottom, c.top); });
  EXPECT_NE(lonely.find("vertex " + std::to_string(n) + " lies in a part"), std::string::npos) << lonely;
  geometry::TriangleMesh unused = c.mesh;
  unused.vertices.conservativeResize(n + 1, 3);
  unused.vertices.row(n) << 1, 1, 1;
  EXPECT_NE(message_of([&] { fibres::harmonic_field(unused, c.bottom, c.top); }).find("used by no triangle"),
            std::string::npos);
  geometry::TriangleMesh bad = c.mesh;
  bad.vertices(3, 1) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(fibres::harmonic_field(bad, c.bottom, c.top), std::invalid_argument);
  const fibres::HarmonicFieldSolver solver(c.mesh, c.bottom, c.top);
  EXPECT_THROW(solver.solve(std::numeric_limits<double>::infinity(), 1), std::invalid_argument);
}

TEST(AttachmentVertices, RadiusAndNearestVertex) {
  const auto c = acute();
  // Points 3 mm below the bottom cap's rim: the vertices within 5 mm of a point or of its
  // projection (its nearest vertex, the rim vertex above it).
  std::vector<model::Landmark> rim;
  for (int j = 0; j < c.segments; ++j) {
    const Eigen::Vector3d p = c.mesh.vertices.row(c.ring_vertex(0, j)).transpose();
    rim.push_back({.name = "rim" + std::to_string(j), .position = p - Eigen::Vector3d(0, 0, 0.003)});
  }
  const auto got = fibres::attachment_vertices(c.mesh, rim);
  std::vector<Eigen::Index> brute;
  for (Eigen::Index v = 0; v < c.mesh.vertex_count(); ++v)
    for (int j = 0; j < c.segments; ++j)
      if ((c.mesh.vertices.row(v).transpose() - rim[size_t(j)].position).norm() <= 0.005 ||
          (c.mesh.vertices.row(v) - c.mesh.vertices.row(c.ring_vertex(0, j))).norm() <= 0.005) {
        brute.push_back(v);
        break;
      }
  EXPECT_EQ(got, brute);
  EXPECT_TRUE(std::is_sorted(got.begin(), got.end()));
  EXPECT_EQ(got.size(), size_t(c.segments));  // the rim (the next ring is 5.8 mm away)
  // An area 3 cm below the cap, beyond the radius, still maps to its nearest vertex (the centre),
  // and to the vertices within the radius of that (none: the rim is 2 cm away).
  const std::vector<model::Landmark> far{{.name = "far", .position = Eigen::Vector3d(0.001, 0, -0.03)}};
  EXPECT_EQ(fibres::attachment_vertices(c.mesh, far), std::vector<Eigen::Index>{c.bottom.back()});
  const auto wide = fibres::attachment_vertices(c.mesh, far, 0.0201);  // the centre's disc: centre and rim
  EXPECT_EQ(wide.size(), size_t(c.segments + 1));
  EXPECT_EQ(fibres::attachment_vertices(c.mesh, far, 0.0), std::vector<Eigen::Index>{c.bottom.back()});
  // Far to the side along x, so the sweep must walk through the whole slab.
  const std::vector<model::Landmark> side{{.name = "side", .position = Eigen::Vector3d(0.5, 0, 0.1)}};
  const auto s = fibres::attachment_vertices(c.mesh, side);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_NEAR(c.mesh.vertices(s[0], 0), 0.02, 1e-12);
}

TEST(AttachmentVertices, MalformedInputThrows) {
  const auto c = acute();
  const std::vector<model::Landmark> one{{.name = "a", .position = Eigen::Vector3d::Zero()}};
  EXPECT_NE(message_of([&] { fibres::attachment_vertices(c.mesh, {}); }).find("no points"), std::string::npos);
  auto nan = one;
  nan[0].position.y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_NE(message_of([&] { fibres::attachment_vertices(c.mesh, nan); }).find("point 0 (a) is not finite"),
            std::string::npos);
  EXPECT_THROW(fibres::attachment_vertices(c.mesh, one, -1), std::invalid_argument);
  geometry::TriangleMesh bad = c.mesh;
  bad.triangles(0, 0) = int32_t(c.mesh.vertex_count());
  EXPECT_THROW(fibres::attachment_vertices(bad, one), std::invalid_argument);
  EXPECT_THROW(fibres::attachment_vertices(geometry::TriangleMesh{}, one), std::invalid_argument);
  EXPECT_NO_THROW(fibres::check_attachments_disjoint(c.bottom, c.top));
  EXPECT_NE(message_of([&] {
              fibres::check_attachments_disjoint({5, 1, 3, 3}, {3, 7, 1});
            }).find("2 shared vertices"),
            std::string::npos);
}

}  // namespace
