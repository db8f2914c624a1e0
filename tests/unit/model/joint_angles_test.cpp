// Joint coordinates back from joint motions (the inverse of joint_motion), and every
// coordinate of a model pose.
#include <model/joint_angles.hpp>
#include <model/kinematics.hpp>
#include <model/phantom.hpp>

#include <gtest/gtest.h>

#include <numbers>

namespace {

constexpr double kDeg = std::numbers::pi / 180;

TEST(JointAngles, CoordinatesComeBackFromTheJointMotion) {
  const auto model = msk::model::make_phantom_model();
  msk::model::Joint hip = *model.find_joint("hip_r");
  for (const double rest : {0.0, 0.3}) {
    hip.coordinates[0].rest_value = rest;
    const std::vector<double> q{50 * kDeg, -20 * kDeg, 35 * kDeg};
    const auto m = msk::model::joint_motion(hip, q);
    const auto back = msk::model::joint_coordinates(hip, m);
    for (size_t i = 0; i < 3; ++i) EXPECT_NEAR(back[i], q[i], 1e-9) << "rest " << rest;
    EXPECT_LT(msk::model::joint_rotation_error(hip, m, back), 1e-9);
  }
  const std::vector<double> wrong(2);
  EXPECT_THROW(msk::model::joint_coordinates(hip, {}, wrong), std::invalid_argument);
}

TEST(JointAngles, CoordinateValuesOfAModelPose) {
  const auto model = msk::model::make_phantom_model();
  const std::map<std::string, double> q{{"hip_flexion_r", 40 * kDeg}, {"hip_adduction_r", -10 * kDeg}, {"hip_rotation_r", 5 * kDeg}};
  const auto motions = msk::model::region_motions(model, q);
  const auto back = msk::model::coordinate_values(model, motions);
  ASSERT_EQ(back.size(), 3u);
  for (const auto& [name, value] : q) EXPECT_NEAR(back.at(name), value, 1e-9) << name;
  EXPECT_THROW(msk::model::coordinate_values(model, {}), std::invalid_argument);
}

}  // namespace
