// A motion/regions sample read as the motion of every model region: poses matched by region
// name in model order, quaternions normalised, missing regions named and unusable (NaN), a zero
// quaternion unusable rather than read as the identity.
#include <model/phantom.hpp>
#include <model/region_poses.hpp>

#include <gtest/gtest.h>

#include <cmath>

namespace {

using namespace msk;

wire::RegionPose pose(const std::string& region, double w, double z, double tx) {
  return {.region = region, .transform = {.q = {w, 0, 0, z}, .t = {tx, 0, 0}}};
}

TEST(SampleMotions, MatchesRegionsByNameInModelOrder) {
  const auto m = model::make_phantom_model();  // regions pelvis, femur_r
  const wire::RegionPoses sample{.subject = m.subject,
                                 .poses = {pose("femur_r", 2, 0, 0.3), pose("tibia_r", 1, 0, 9),
                                           pose("pelvis", 1, 0, 0.1), pose("pelvis", 1, 1, 0.2)}};
  const auto s = model::sample_motions(m, sample);
  ASSERT_EQ(s.motions.size(), 2u);
  EXPECT_TRUE(s.missing.empty());
  // pelvis: its last pose, a quarter turn about z once normalised.
  EXPECT_NEAR(s.motions[0].rotation.w(), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(s.motions[0].rotation.z(), std::sqrt(0.5), 1e-15);
  EXPECT_DOUBLE_EQ(s.motions[0].translation.x(), 0.2);
  // femur_r: (2, 0, 0, 0) normalised to the identity.
  EXPECT_DOUBLE_EQ(s.motions[1].rotation.w(), 1.0);
  EXPECT_DOUBLE_EQ(s.motions[1].translation.x(), 0.3);
}

TEST(SampleMotions, MissingAndDegenerateRegionsAreUnusable) {
  const auto m = model::make_phantom_model();
  const auto missing = model::sample_motions(m, {.subject = m.subject, .poses = {pose("pelvis", 1, 0, 0)}});
  ASSERT_EQ(missing.missing, std::vector<std::string>{"femur_r"});
  EXPECT_FALSE(missing.motions[1].translation.allFinite());
  EXPECT_TRUE(missing.motions[0].translation.allFinite());
  EXPECT_EQ(model::join_names({"a", "b"}), "a, b");

  const auto zero = model::sample_motions(m, {.poses = {pose("pelvis", 0, 0, 0), pose("femur_r", std::nan(""), 0, 0)}});
  EXPECT_TRUE(zero.missing.empty());
  EXPECT_FALSE(zero.motions[0].translation.allFinite());
  EXPECT_FALSE(zero.motions[1].translation.allFinite());
}

}  // namespace
