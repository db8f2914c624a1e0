// Isolines of the harmonic field on the cylinder phantom (one circular loop per level at the
// right height), levels through vertices, several loops, the levels of a fibre, bad input.
#include <fibres/harmonic_field.hpp>
#include <fibres/isolines.hpp>

#include <gtest/gtest.h>

#include "fibres/cylinder_phantom.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace {

using namespace msk;
using test_data::make_cylinder;

/// Twice the signed area of the loop's projection on the xy plane.
double signed_area_xy(const fibres::Contour& c) {
  double a = 0;
  for (size_t i = 0; i < c.points.size(); ++i) {
    const auto& p = c.points[i];
    const auto& q = c.points[(i + 1) % c.points.size()];
    a += p.x() * q.y() - q.x() * p.y();
  }
  return a;
}

void expect_no_repeated_points(const fibres::Contour& c) {
  for (size_t i = 0; i < c.points.size(); ++i)
    EXPECT_GT((c.points[(i + 1) % c.points.size()] - c.points[i]).norm(), 1e-12) << "point " << i;
}

TEST(Isolines, OneCircleAtTheRightHeightPerLevel) {
  const auto c = make_cylinder(0.02, 0.2, 24, 40, true);
  const Eigen::VectorXd u = fibres::harmonic_field(c.mesh, c.bottom, c.top);
  const double inner = c.radius * std::cos(std::numbers::pi / c.segments);
  for (const double level : fibres::isoline_levels(15)) {
    const auto loops = fibres::isolines(c.mesh, u, level);
    ASSERT_EQ(loops.size(), 1u) << level;
    const auto& loop = loops[0];
    EXPECT_EQ(loop.points.size(), size_t(2 * c.segments));  // one point per side triangle of the band
    for (const auto& p : loop.points) {
      EXPECT_NEAR(p.z(), level * c.length, 1e-9);
      EXPECT_GE(p.head<2>().norm(), inner - 1e-12);
      EXPECT_LE(p.head<2>().norm(), c.radius + 1e-12);
    }
    EXPECT_NEAR(loop.length_m, 2 * std::numbers::pi * c.radius, 0.01 * 2 * std::numbers::pi * c.radius);
    EXPECT_GT(signed_area_xy(loop), 0);  // higher values (+z) on the left seen from outside: counter-clockwise
    expect_no_repeated_points(loop);
  }
}

TEST(Isolines, LevelThroughVertices) {
  const auto c = make_cylinder(0.02, 0.2, 24, 40, true);
  Eigen::VectorXd u = c.mesh.vertices.col(2) / c.length;  // exactly equal on each ring
  for (const int ring : {1, 5, 20, 38}) {
    const double level = u(c.ring_vertex(ring, 0));
    const auto loops = fibres::isolines(c.mesh, u, level);
    ASSERT_EQ(loops.size(), 1u) << ring;
    EXPECT_EQ(loops[0].points.size(), size_t(c.segments)) << ring;  // the ring's own vertices, each once
    for (const auto& p : loops[0].points) EXPECT_EQ(p.z(), c.mesh.vertices(c.ring_vertex(ring, 0), 2));
    expect_no_repeated_points(loops[0]);
  }
  // The level of the top cap: everything is below except vertices exactly at it.
  EXPECT_EQ(fibres::isolines(c.mesh, u, 1.0).size(), 1u);
  EXPECT_TRUE(fibres::isolines(c.mesh, u, 1.5).empty());
  EXPECT_TRUE(fibres::isolines(c.mesh, u, -0.5).empty());
}

TEST(Isolines, SeveralLoopsLongestFirst) {
  // A cone-like cylinder (radius growing with z) and a field symmetric about mid-height: the
  // level 0.5 is cut twice, the upper (wider) loop first.
  auto c = make_cylinder(0.02, 0.2, 24, 40, false);
  for (Eigen::Index v = 0; v < c.mesh.vertex_count(); ++v)
    c.mesh.vertices.row(v).head<2>() *= 1 + c.mesh.vertices(v, 2) / c.length;
  Eigen::VectorXd u(c.mesh.vertex_count());
  for (Eigen::Index v = 0; v < u.size(); ++v) u(v) = std::abs(2 * c.mesh.vertices(v, 2) / c.length - 1);
  const auto loops = fibres::isolines(c.mesh, u, 0.5 + 1e-3);
  ASSERT_EQ(loops.size(), 2u);
  EXPECT_GT(loops[0].length_m, loops[1].length_m);
  EXPECT_GT(loops[0].points[0].z(), 0.1);
  EXPECT_LT(loops[1].points[0].z(), 0.1);
}

TEST(Isolines, Levels) {
  const auto l = fibres::isoline_levels(15);
  ASSERT_EQ(l.size(), 16u);
  EXPECT_DOUBLE_EQ(l.front(), fibres::kIsolineLevelInset);
  EXPECT_DOUBLE_EQ(l.back(), 1 - fibres::kIsolineLevelInset);
  for (size_t i = 1; i < l.size(); ++i) EXPECT_NEAR(l[i] - l[i - 1], l[1] - l[0], 1e-15);
  EXPECT_EQ(fibres::isoline_levels(1).size(), 2u);
  EXPECT_GT(fibres::isoline_levels(100000)[1], fibres::isoline_levels(100000)[0]);
  EXPECT_THROW(fibres::isoline_levels(0), std::invalid_argument);
  EXPECT_THROW(fibres::isoline_levels(-3), std::invalid_argument);
  EXPECT_THROW(fibres::isoline_levels(100001), std::invalid_argument);
}

TEST(Isolines, MalformedInputThrows) {
  const auto c = make_cylinder(0.02, 0.2, 24, 40, true);
  Eigen::VectorXd u = c.mesh.vertices.col(2) / c.length;
  EXPECT_THROW(fibres::isolines(c.mesh, u.head(5), 0.5), std::invalid_argument);
  EXPECT_THROW(fibres::isolines(c.mesh, u, std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
  Eigen::VectorXd bad = u;
  bad(7) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(fibres::isolines(c.mesh, bad, 0.5), std::invalid_argument);
  // A hole in the side at mid-height: the loop through it does not close.
  geometry::TriangleMesh open = c.mesh;
  const Eigen::Index hole = 2 * c.segments * 19;  // first triangle of the band between rings 19 and 20
  open.triangles.row(hole) = open.triangles.row(open.triangle_count() - 1);
  open.triangles.conservativeResize(open.triangle_count() - 1, 3);
  const double mid = 0.5 * (u(c.ring_vertex(19, 0)) + u(c.ring_vertex(20, 0)));
  try {
    fibres::isolines(open, u, mid);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("does not close"), std::string::npos) << e.what();
  }
  EXPECT_EQ(fibres::isolines(open, u, 0.25).size(), 1u);  // levels away from the hole still close
}

}  // namespace
