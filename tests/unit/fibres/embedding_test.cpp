// The embedded mode: a decomposition's binding reproduces its fibres on the rest surface, moves
// them rigidly with a rigidly moved surface, follows a stretched cylinder, and rejects a mesh
// of another size.
#include <fibres/decomposition.hpp>

#include <gtest/gtest.h>

#include "cylinder_phantom.hpp"
#include "support/expect_invalid.hpp"

#include <Eigen/Geometry>

#include <cmath>

namespace {

using namespace msk;

constexpr double kRadius = 0.02, kLength = 0.2;

std::vector<model::Landmark> cap_area(double z) { return test_data::cap_area(kRadius, z); }

const test_data::Cylinder& cylinder() {
  static const auto c = test_data::make_cylinder(kRadius, kLength, 32, 21, true);
  return c;
}

const fibres::FibreSet& decomposition() {
  static const auto set =
      fibres::decompose(cylinder().mesh, cap_area(0), cap_area(kLength), {.fibres = 100, .segments = 15});
  return set;
}

TEST(Embedding, RestSurfaceReproducesTheDecomposition) {
  const auto& set = decomposition();
  fibres::FibreFrame frame;
  set.binding.evaluate(cylinder().mesh.vertices, frame);
  ASSERT_EQ(frame.fibres, 100);
  ASSERT_EQ(frame.segments, 15);
  double worst = 0;
  for (int f = 0; f < frame.fibres; ++f) {
    for (int k = 0; k <= frame.segments; ++k)
      worst = std::max(worst, (frame.point(f, k) - set.fibres[size_t(f)].points[size_t(k)]).norm());
    EXPECT_DOUBLE_EQ(frame.lengths[size_t(f)], set.fibres[size_t(f)].length_m);
  }
  EXPECT_EQ(worst, 0.0);
  std::printf("binding: %zu coefficients for %d fibre points, %zu anchored inside\n", set.binding.coefficient_count(),
              frame.fibres * (frame.segments + 1), set.binding.anchored_points());
}

TEST(Embedding, RigidMotionMovesTheFibresRigidly) {
  const auto& set = decomposition();
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(0.1, -0.3, 0.05);
  geometry::VertexMatrix moved = cylinder().mesh.vertices;
  for (Eigen::Index v = 0; v < moved.rows(); ++v) moved.row(v) = (r * moved.row(v).transpose() + t).transpose();
  fibres::FibreFrame frame;
  set.binding.evaluate(moved, frame);
  double worst = 0;
  for (int f = 0; f < frame.fibres; ++f) {
    for (int k = 0; k <= frame.segments; ++k)
      worst = std::max(worst, (frame.point(f, k) - (r * set.fibres[size_t(f)].points[size_t(k)] + t)).norm());
    EXPECT_NEAR(frame.lengths[size_t(f)], set.fibres[size_t(f)].length_m, 1e-7);
  }
  // 0.1 µm: the mean value weights are applied in single precision.
  EXPECT_LT(worst, 1e-7);
}

TEST(Embedding, FibresFollowAStretchedCylinder) {
  // The surface stretched by 10 % along its axis: the interior fibre points stay on their
  // (x, y) with z stretched, exactly (contour points are fixed edge interpolations); the ends
  // are held in their attachment vertex's frame, which tilts on the cap rim as the side
  // triangles stretch, so the lengths grow by 10 % within 0.5 %.
  const auto& set = decomposition();
  geometry::VertexMatrix stretched = cylinder().mesh.vertices;
  stretched.col(2) *= 1.1;
  fibres::FibreFrame frame;
  set.binding.evaluate(stretched, frame);
  for (int f = 0; f < frame.fibres; ++f) {
    EXPECT_NEAR(frame.lengths[size_t(f)] / set.fibres[size_t(f)].length_m, 1.1, 5e-3) << "fibre " << f;
    const auto& rest = set.fibres[size_t(f)].points;
    for (int k = 1; k < frame.segments; ++k) {
      EXPECT_NEAR(frame.point(f, k).x(), rest[size_t(k)].x(), 1e-7);
      EXPECT_NEAR(frame.point(f, k).z(), 1.1 * rest[size_t(k)].z(), 1e-7);
    }
  }
}

TEST(Embedding, RejectsAMeshOfAnotherSize) {
  fibres::FibreFrame frame;
  const geometry::VertexMatrix fewer = cylinder().mesh.vertices.topRows(10);
  test_data::expect_invalid([&] { decomposition().binding.evaluate(fewer, frame); }, "vertices");
  test_data::expect_invalid([&] { fibres::SurfaceBinding{}.evaluate(fewer, frame); }, "empty");
}

}  // namespace
