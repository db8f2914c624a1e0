// The kinematics of OpenSim's gait2392 subject01 model in its 23 coordinates: OpenSim's
// functions and their derivatives (the knee's SimmSplines), the bodies' frames against the
// atlas's forward kinematics (its own composition of the joints, checked against the static
// trial), and every marker's analytic Jacobian against central differences.
#include <kinematics/forward.hpp>
#include <kinematics/multibody.hpp>

#include <atlas/osim_patient.hpp>
#include <io/osim.hpp>

#include "support/data_root.hpp"

#include <gtest/gtest.h>

#include <random>

namespace {

namespace k = msk::kinematics;
using msk::test_data::data_root;

const msk::io::OsimModel& gait2392() {
  static const auto model = msk::io::read_osim(data_root() / "gait2392-subject01" / "subject01_simbody.osim");
  return model;
}

/// A pose within every coordinate's range, the same for every run.
Eigen::VectorXd random_pose(const k::Multibody& mb, unsigned seed) {
  std::mt19937 rng(seed);
  Eigen::VectorXd q = mb.default_coordinates();
  for (size_t c = 0; c < mb.coordinates().size(); ++c) {
    const auto& co = mb.coordinates()[c];
    const bool translation = co.motion_type == msk::io::osim::MotionType::translational;
    const double lo = translation ? co.default_value - 0.2 : std::max(co.range_min, -1.2);
    const double hi = translation ? co.default_value + 0.2 : std::min(co.range_max, 1.2);
    q[static_cast<Eigen::Index>(c)] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

TEST(KinematicsFunction, SplineDerivativesAreTheSlopes) {
  // The knee's translation splines, and a natural spline and a polynomial of the same points.
  const auto* knee = gait2392().find_joint("knee_r");
  ASSERT_NE(knee, nullptr);
  for (int axis = 3; axis < 5; ++axis) {
    const auto& f = knee->spatial_transform[static_cast<size_t>(axis)].function;
    ASSERT_EQ(f.type, msk::io::osim::FunctionType::simm_spline);
    const k::Function spline(f);
    for (size_t i = 0; i < f.x.size(); ++i) EXPECT_NEAR(spline.value(f.x[i]), f.scale * f.y[i], 1e-12);
    for (double x = -2.5; x <= 2.5; x += 0.01) {
      const double h = 1e-6, fd = (spline.value(x + h) - spline.value(x - h)) / (2 * h);
      EXPECT_NEAR(spline.derivative(x), fd, 1e-6) << "x " << x;
    }
  }
  const k::Function poly(msk::io::osim::Function{.type = msk::io::osim::FunctionType::polynomial_function,
                                                 .coefficients = {2, -1, 0.5, 3}});
  EXPECT_NEAR(poly.value(1.5), 2 * 3.375 - 2.25 + 0.75 + 3, 1e-12);
  EXPECT_NEAR(poly.derivative(1.5), 6 * 2.25 - 3 + 0.5, 1e-12);
}

TEST(KinematicsFunction, UnusableFunctionsAreNamedErrors) {
  using msk::io::osim::Function;
  using msk::io::osim::FunctionType;
  EXPECT_THROW(k::Function(Function{.type = FunctionType::simm_spline, .x = {0, 0, 1}, .y = {0, 1, 2}}),
               k::KinematicsError);
  EXPECT_THROW(k::Function(Function{.type = FunctionType::linear_function, .coefficients = {1}}), k::KinematicsError);
  EXPECT_THROW(k::Function(Function{.type = FunctionType::unsupported, .class_name = "Sine"}), k::KinematicsError);
}

TEST(KinematicsGait2392, EveryCoordinateAndMarkerIsThere) {
  const k::Multibody mb(gait2392());
  EXPECT_EQ(mb.bodies().size(), 12u);
  EXPECT_EQ(mb.coordinates().size(), 23u);
  EXPECT_EQ(mb.markers().size(), gait2392().markers.size());
  for (const char* c : {"pelvis_tilt", "pelvis_tx", "pelvis_ty", "pelvis_tz", "knee_angle_r", "mtp_angle_l"})
    EXPECT_TRUE(mb.coordinate_index(c)) << c;
  // Parents come before their children.
  for (size_t b = 0; b < mb.bodies().size(); ++b) EXPECT_LT(mb.bodies()[b].parent, static_cast<int>(b));
}

TEST(KinematicsGait2392, BodyFramesAreTheAtlasForwardKinematics) {
  const k::Multibody mb(gait2392());
  k::MultibodyPose pose;
  for (unsigned seed = 1; seed <= 20; ++seed) {
    const Eigen::VectorXd q = random_pose(mb, seed);
    std::map<std::string, double> values;
    for (size_t c = 0; c < mb.coordinates().size(); ++c)
      values[mb.coordinates()[c].name] = q[static_cast<Eigen::Index>(c)];
    const auto reference = msk::atlas::osim_body_poses(gait2392(), values);
    k::pose_at(mb, q, pose);
    for (size_t b = 0; b < mb.bodies().size(); ++b) {
      const auto& want = reference.at(mb.bodies()[b].name);
      EXPECT_LT((pose.body[b].translation() - want.translation).norm(), 1e-12) << mb.bodies()[b].name;
      EXPECT_LT((pose.body[b].linear() - want.rotation.toRotationMatrix()).norm(), 1e-12) << mb.bodies()[b].name;
    }
  }
}

TEST(KinematicsGait2392, MarkerJacobiansAreTheDerivatives) {
  const k::Multibody mb(gait2392());
  k::MultibodyPose pose, moved;
  const auto n = static_cast<Eigen::Index>(mb.coordinates().size());
  Eigen::Matrix<double, 3, Eigen::Dynamic> j(3, n);
  for (unsigned seed = 1; seed <= 10; ++seed) {
    const Eigen::VectorXd q = random_pose(mb, seed);
    k::pose_at(mb, q, pose);
    for (const auto& m : mb.markers()) {
      const Eigen::Vector3d x = k::point_position(pose, m.body, m.location);
      k::point_jacobian(mb, pose, m.body, x, j);
      for (Eigen::Index c = 0; c < n; ++c) {
        const double h = 1e-6;
        Eigen::VectorXd a = q, b = q;
        a[c] += h;
        b[c] -= h;
        k::pose_at(mb, a, moved);
        const Eigen::Vector3d xa = k::point_position(moved, m.body, m.location);
        k::pose_at(mb, b, moved);
        const Eigen::Vector3d fd = (xa - k::point_position(moved, m.body, m.location)) / (2 * h);
        EXPECT_LT((j.col(c) - fd).norm(), 1e-7) << m.name << " d/d " << mb.coordinates()[static_cast<size_t>(c)].name;
      }
    }
  }
}

}  // namespace
