// Moment arms of lines of action as OpenSim defines them, r = −∂l/∂q (MomentArmSolver): a line
// over a single pin joint against the closed form; a line wrapping a sphere centred on the
// joint axis against the geometric moment arm (the sphere's radius); each against the central
// difference of the solved lengths through the model's kinematics; the coordinates a path does
// not cross get 0.
#include <wrapping/lines.hpp>
#include <wrapping/moment_arms.hpp>

#include <model/kinematics.hpp>
#include <model/phantom.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace {

namespace model = msk::model;
namespace wrapping = msk::wrapping;

/// Region "a" (the root) and "b" below it through pin joint "pin" about z at the origin (q),
/// a third region "c" below "a" through "side" about x (a coordinate no line crosses); one
/// muscle from `origin` on a to `insertion` on b, over `obstacle` on a when given.
model::PatientModel pin_model(const Eigen::Vector3d& origin, const Eigen::Vector3d& insertion,
                              std::optional<model::Obstacle> obstacle = std::nullopt) {
  model::PatientModel m{.subject = "pin"};
  m.regions = {{.name = "a"}, {.name = "b", .parent = "a"}, {.name = "c", .parent = "a"}};
  m.joints.push_back({.name = "pin",
                      .kind = model::JointKind::hinge,
                      .parent_region = "a",
                      .child_region = "b",
                      .coordinates = {{.name = "q", .axis = Eigen::Vector3d::UnitZ()}}});
  m.joints.push_back({.name = "side",
                      .kind = model::JointKind::hinge,
                      .parent_region = "a",
                      .child_region = "c",
                      .centre = {0, 1, 0},
                      .coordinates = {{.name = "s", .axis = Eigen::Vector3d::UnitX()}}});
  model::Muscle mu{.name = "m", .origin_region = "a", .insertion_region = "b"};
  model::LineOfAction line{.name = "m_line",
                           .points = {{.region = "a", .position = origin}, {.region = "b", .position = insertion}}};
  if (obstacle) {
    mu.obstacles.push_back(*obstacle);
    line.obstacles.push_back(obstacle->name);
  }
  mu.lines.push_back(line);
  m.muscles.push_back(mu);
  return m;
}

struct Solved {
  double arm = 0;      // MomentArmSolver's, about q
  double central = 0;  // −(l(q+h) − l(q−h)) / 2h through region_motions
  double length = 0;
  bool wrapped = false;
  double other = 1;  // about s
};

Solved solve(const model::PatientModel& m, double q) {
  wrapping::LineOfActionSolver lines(m);
  const wrapping::MomentArmSolver arms(m);
  const auto at = [&](double x) {
    const std::map<std::string, double> c{{"q", x}, {"s", 0.2}};
    return std::pair{model::region_motions(m, c), c};
  };
  const auto [motions, coordinates] = at(q);
  const auto path = lines.solve(motions, coordinates)[0].lines.at(0);
  EXPECT_EQ(arms.coordinates(), (std::vector<std::string>{"q", "s"}));
  const auto r = arms.moment_arms(path, motions, coordinates);
  const double h = 1e-6;
  wrapping::LineOfActionSolver plus(m), minus(m);
  const auto [mp, cp] = at(q + h);
  const auto [mm, cm] = at(q - h);
  const double lp = plus.solve(mp, cp)[0].lines.at(0).length, lm = minus.solve(mm, cm)[0].lines.at(0).length;
  return {.arm = r[0], .central = -(lp - lm) / (2 * h), .length = path.length, .wrapped = path.wrapped, .other = r[1]};
}

TEST(MomentArms, AStraightLineOverAPinJointIsTheClosedForm) {
  const Eigen::Vector3d a(-0.2, 0.05, 0.01), b(0.3, 0.04, -0.02);
  const auto m = pin_model(a, b);
  for (const double q : {-0.6, 0.0, 0.4, 1.1}) {
    const Solved s = solve(m, q);
    // l = |a − R(q) b|: dl/dq = −(a − R b) · (ẑ × R b) / l.
    const Eigen::Vector3d rb = Eigen::AngleAxisd(q, Eigen::Vector3d::UnitZ()) * b;
    const double closed = (a - rb).dot(Eigen::Vector3d::UnitZ().cross(rb)) / (a - rb).norm();
    EXPECT_NEAR(s.arm, closed, 1e-12) << "q " << q;
    EXPECT_NEAR(s.arm, s.central, 1e-7) << "q " << q;
    EXPECT_EQ(s.other, 0.0);  // the line does not cross "side"
  }
}

TEST(MomentArms, ALineWrappingASphereOnTheAxisHasTheRadiusAsItsArm) {
  const double radius = 0.05;
  const model::Obstacle ball{
      .name = "ball", .region = "a", .shape = model::ObstacleShape::sphere, .radii = {radius, 0, 0}};
  // Both ends in the plane z = 0 and closer to the x axis than the radius: the line wraps the
  // sphere, its arc in that plane about the joint axis.
  const auto m = pin_model({-0.3, 0.01, 0}, {0.3, 0.01, 0}, ball);
  for (const double q : {-0.3, 0.0, 0.25}) {
    const Solved s = solve(m, q);
    ASSERT_TRUE(s.wrapped) << "q " << q;
    EXPECT_NEAR(std::abs(s.arm), radius, 1e-9) << "q " << q;
    EXPECT_NEAR(s.arm, s.central, 1e-6) << "q " << q;
  }
}

// A ball joint away from its rest pose: every coordinate of the phantom's hip at once, each
// muscle's line against the central difference of its length along that coordinate alone
// (the others held) through the model's kinematics.
TEST(MomentArms, EveryCoordinateOfABallJointAwayFromRestIsTheCentralDifference) {
  const auto m = model::make_phantom_model();
  const wrapping::MomentArmSolver arms(m);
  std::map<std::string, double> q{{"hip_flexion_r", 0.45}, {"hip_adduction_r", -0.25}, {"hip_rotation_r", 0.35}};
  const auto length_at = [&](const std::map<std::string, double>& c, size_t muscle) {
    wrapping::LineOfActionSolver lines(m);
    return lines.solve(model::region_motions(m, c), c)[muscle].lines.at(0).length;
  };
  wrapping::LineOfActionSolver lines(m);
  const auto motions = model::region_motions(m, q);
  const auto& solved = lines.solve(motions, q);
  const double h = 1e-6;
  for (size_t mu = 0; mu < solved.size(); ++mu) {
    const auto r = arms.moment_arms(solved[mu].lines.at(0), motions, q);
    for (size_t a = 0; a < arms.coordinates().size(); ++a) {
      auto plus = q, minus = q;
      plus[arms.coordinates()[a]] += h, minus[arms.coordinates()[a]] -= h;
      const double central = -(length_at(plus, mu) - length_at(minus, mu)) / (2 * h);
      EXPECT_NEAR(r[a], central, 1e-7) << solved[mu].muscle << " about " << arms.coordinates()[a];
    }
  }
}

}  // namespace
