// Mean value coordinates (linear precision on convex and concave polygons, on edges and
// vertices, outside) and the mapping of template sections onto 3D contours.
#include <fibres/mean_value.hpp>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

namespace {

using namespace msk::fibres;
using Polygon = std::vector<Eigen::Vector2d>;

/// Σ w = 1 and Σ w·v = p.
void expect_linear_precision(const Polygon& polygon, const Eigen::Vector2d& p) {
  const Eigen::VectorXd w = mean_value_coordinates(polygon, p);
  ASSERT_EQ(w.size(), static_cast<Eigen::Index>(polygon.size()));
  EXPECT_NEAR(w.sum(), 1.0, 1e-12);
  Eigen::Vector2d q = Eigen::Vector2d::Zero();
  for (size_t i = 0; i < polygon.size(); ++i) q += w[static_cast<Eigen::Index>(i)] * polygon[i];
  EXPECT_NEAR((q - p).norm(), 0.0, 1e-11) << p.transpose();
}

Polygon regular(int n, double radius) {
  Polygon out;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * std::numbers::pi * i / n;
    out.emplace_back(radius * std::cos(a), radius * std::sin(a));
  }
  return out;
}

/// A concave star (alternating radii) and an L shape, clockwise.
Polygon star() {
  Polygon out;
  for (int i = 0; i < 10; ++i) {
    const double a = 2 * std::numbers::pi * i / 10, r = i % 2 == 0 ? 1.0 : 0.4;
    out.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  return out;
}
const Polygon l_shape{{0, 0}, {0, 2}, {1, 2}, {1, 1}, {2, 1}, {2, 0}};

TEST(MeanValue, ConvexPolygonPositiveAndLinear) {
  const Polygon hexagon = regular(6, 2.0);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int n = 0; n < 200; ++n) {
    const Eigen::Vector2d p(u(rng), u(rng));
    if (p.norm() > 1.7) continue;  // inside the hexagon (inradius √3)
    expect_linear_precision(hexagon, p);
    EXPECT_GE(mean_value_coordinates(hexagon, p).minCoeff(), 0.0);
  }
}

TEST(MeanValue, ConcavePolygonsLinear) {
  for (const auto& p : {Eigen::Vector2d(0.1, 0.05), Eigen::Vector2d(-0.3, 0.1), Eigen::Vector2d(0.35, 0.0)})
    expect_linear_precision(star(), p);
  for (const auto& p :
       {Eigen::Vector2d(0.5, 1.5), Eigen::Vector2d(1.5, 0.5), Eigen::Vector2d(0.9, 0.9), Eigen::Vector2d(1.01, 1.01)})
    expect_linear_precision(l_shape, p);
  // Outside (in the L's notch and beyond): still well defined and linear.
  expect_linear_precision(l_shape, Eigen::Vector2d(1.5, 1.5));
  expect_linear_precision(l_shape, Eigen::Vector2d(3.0, -1.0));
}

TEST(MeanValue, VerticesAndEdges) {
  for (size_t i = 0; i < l_shape.size(); ++i) {
    const Eigen::VectorXd w = mean_value_coordinates(l_shape, l_shape[i]);
    EXPECT_EQ(w[static_cast<Eigen::Index>(i)], 1.0);
    EXPECT_EQ(w.cwiseAbs().sum(), 1.0);
  }
  // A quarter of the way along the edge from vertex 3 (1,1) to vertex 4 (2,1), the reflex corner.
  const Eigen::VectorXd w = mean_value_coordinates(l_shape, Eigen::Vector2d(1.25, 1));
  EXPECT_NEAR(w[3], 0.75, 1e-15);
  EXPECT_NEAR(w[4], 0.25, 1e-15);
  EXPECT_NEAR(w.cwiseAbs().sum(), 1.0, 1e-15);
  expect_linear_precision(l_shape, Eigen::Vector2d(0, 0.3));  // closing edge
  expect_linear_precision(regular(7, 1.0), 0.5 * (regular(7, 1.0)[2] + regular(7, 1.0)[3]));
  // Very near an edge: continuous with the edge case.
  const Eigen::VectorXd near = mean_value_coordinates(l_shape, Eigen::Vector2d(1.25, 1 - 1e-9));
  EXPECT_NEAR(near[3], 0.75, 1e-6);
  EXPECT_NEAR(near[4], 0.25, 1e-6);
}

TEST(MeanValue, BadPolygonsThrow) {
  EXPECT_THROW(mean_value_coordinates({{0, 0}, {1, 0}}, Eigen::Vector2d(0.5, 0.5)), std::invalid_argument);
  EXPECT_THROW(mean_value_coordinates({{0, 0}, {1, 0}, {0, NAN}}, Eigen::Vector2d(0.1, 0.1)), std::invalid_argument);
  EXPECT_THROW(mean_value_coordinates(l_shape, Eigen::Vector2d(NAN, 0)), std::invalid_argument);
}

TEST(MeanValue, UnitSquarePolygon) {
  const auto poly = unit_square_polygon(64);
  ASSERT_EQ(poly.size(), 64u);
  EXPECT_EQ(poly[0], Eigen::Vector2d(0, 0));
  EXPECT_EQ(poly[16], Eigen::Vector2d(1, 0));
  EXPECT_EQ(poly[32], Eigen::Vector2d(1, 1));
  EXPECT_EQ(poly[48], Eigen::Vector2d(0, 1));
  for (size_t j = 0; j < 64; ++j) EXPECT_NEAR((poly[(j + 1) % 64] - poly[j]).norm(), 1.0 / 16, 1e-15);
  for (int bad : {0, 3, 62, max_polygon_samples + 4}) EXPECT_THROW(unit_square_polygon(bad), std::invalid_argument);
}

TEST(MeanValue, ResampleClosedByArcLength) {
  // A unit square with uneven vertices (and a repeated last point), started at index 2 = (1, 0).
  const std::vector<Eigen::Vector3d> c{{0, 0, 0}, {0.3, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0.2, 1, 0}, {0, 1, 0}, {0, 0, 0}};
  const auto r = resample_closed(c, 8, 2);
  ASSERT_EQ(r.size(), 8u);
  EXPECT_NEAR((r[0] - Eigen::Vector3d(1, 0, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((r[1] - Eigen::Vector3d(1, 0.5, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((r[2] - Eigen::Vector3d(1, 1, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((r[6] - Eigen::Vector3d(0, 0, 0)).norm(), 0, 1e-15);
  EXPECT_NEAR((r[7] - Eigen::Vector3d(0.5, 0, 0)).norm(), 0, 1e-15);
  for (size_t j = 0; j < 8; ++j) EXPECT_NEAR((r[(j + 1) % 8] - r[j]).norm(), 0.5, 1e-12);
  EXPECT_THROW(resample_closed(c, 8, 7), std::invalid_argument);
  EXPECT_THROW(resample_closed(c, 2, 0), std::invalid_argument);
  EXPECT_THROW(resample_closed({{1, 1, 1}, {1, 1, 1}, {1, 1, 1}}, 8, 0), std::invalid_argument);
  EXPECT_THROW(resample_closed({{0, 0, 0}, {1, 0, 0}}, 8, 0), std::invalid_argument);
  EXPECT_THROW(resample_closed({{0, 0, 0}, {1, 0, 0}, {0, NAN, 0}}, 8, 0), std::invalid_argument);
}

/// Grid points of the unit square, boundary included.
std::vector<Eigen::Vector2d> grid(int n) {
  std::vector<Eigen::Vector2d> out;
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j) out.emplace_back(static_cast<double>(i) / n, static_cast<double>(j) / n);
  return out;
}

TEST(MeanValue, SquareContourGivesTheSimilarityImage) {
  // The unit square boundary scaled by 0.03, rotated and moved in 3D, 5 points a side, with
  // the image of the corner (0, 0) at index 5.
  const Eigen::Matrix3d rotation = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d offset(0.1, -0.2, 0.9);
  auto image = [&](const Eigen::Vector2d& p) -> Eigen::Vector3d {
    return rotation * Eigen::Vector3d(0.03 * p.x(), 0.03 * p.y(), 0) + offset;
  };
  const Polygon square = unit_square_polygon(20);
  std::vector<Eigen::Vector3d> contour;
  for (size_t k = 0; k < 20; ++k) contour.push_back(image(square[(k + 15) % 20]));
  ASSERT_NEAR((contour[5] - image({0, 0})).norm(), 0, 1e-15);
  const auto points = grid(8);
  const auto mapped = map_section(points, contour, 64, 5);
  ASSERT_EQ(mapped.size(), points.size());
  for (size_t k = 0; k < points.size(); ++k) EXPECT_NEAR((mapped[k] - image(points[k])).norm(), 0, 1e-12);
}

TEST(MeanValue, CircleContourKeepsPointsInside) {
  const double radius = 0.05;
  const Eigen::Vector3d centre(1, 2, 3), e1(0, 0.6, 0.8), e2(1, 0, 0);
  std::vector<Eigen::Vector3d> contour;
  for (int j = 0; j < 37; ++j) {
    const double a = 2 * std::numbers::pi * j / 37;
    contour.push_back(centre + radius * (std::cos(a) * e1 + std::sin(a) * e2));
  }
  const Eigen::Vector3d normal = e1.cross(e2);
  for (const auto& q : map_section(grid(10), contour, 64, 0)) {
    EXPECT_LE((q - centre).norm(), radius * (1 + 1e-12));
    EXPECT_NEAR((q - centre).dot(normal), 0, 1e-12);
  }
  // Interior points strictly inside, the centre of the square to the centre of the circle.
  const auto middle = map_section({{0.5, 0.5}, {0.1, 0.9}}, contour, 64, 0);
  EXPECT_NEAR((middle[0] - centre).norm(), 0, 1e-3 * radius);
  EXPECT_LT((middle[1] - centre).norm(), radius * 0.999);
  EXPECT_THROW(map_section({{NAN, 0.5}}, contour), std::invalid_argument);
  EXPECT_THROW(map_section({{0.5, 0.5}}, contour, 30), std::invalid_argument);
}

}  // namespace
