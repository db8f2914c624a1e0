// The retargeting skeleton of a patient model: a leaf region's end point from its landmarks,
// else from its bones' vertices, else none (the region keeps its own motion); a root without
// landmarks is a named error.
#include <fusion/model_skeleton.hpp>

#include <model/phantom.hpp>

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

namespace {

namespace fusion = msk::fusion;
namespace model = msk::model;

model::Region& femur(model::PatientModel& m) { return m.regions[1]; }

TEST(ModelSkeleton, ALeafEndsAtItsFarthestLandmarks) {
  const auto m = model::make_phantom_model();
  const auto s = fusion::make_model_skeleton(m);
  ASSERT_EQ(s.skeleton.points.size(), 3u);  // pelvis, hip_r, femur_r_end
  EXPECT_EQ(s.skeleton.points[2], "femur_r_end");
  EXPECT_EQ(s.distal[1], 2);
  // The femur's farthest landmarks are the four at the knee end.
  Eigen::Vector3d knee = Eigen::Vector3d::Zero();
  for (const auto& l : m.regions[1].landmarks)
    if (l.name == "RFCL" || l.name == "RFCM" || l.name == "R_Lat_Epi" || l.name == "R_Med_Epi") knee += l.position / 4;
  EXPECT_LT((s.rest[2] - knee).norm(), 1e-12);
}

TEST(ModelSkeleton, ALeafWithoutLandmarksEndsAtItsBonesFarthestVertices) {
  const auto with_landmarks = fusion::make_model_skeleton(model::make_phantom_model());
  auto m = model::make_phantom_model();
  femur(m).landmarks.clear();
  const auto s = fusion::make_model_skeleton(m);
  ASSERT_EQ(s.skeleton.points.size(), 3u);
  // The capsule's far cap, about the knee: within the femur's radius of the landmarks' end.
  const double from_landmarks = (s.rest[2] - with_landmarks.rest[2]).norm();
  EXPECT_LT(from_landmarks, 0.04) << from_landmarks;
  EXPECT_GT((s.rest[2] - s.rest[1]).norm(), 0.3);  // a femur's length from the hip
}

TEST(ModelSkeleton, ALeafWithNeitherKeepsItsOwnMotion) {
  auto m = model::make_phantom_model();
  femur(m).landmarks.clear();
  std::erase_if(m.meshes, [](const model::MeshPart& p) { return p.region == "femur_r"; });
  const auto s = fusion::make_model_skeleton(m);
  ASSERT_EQ(s.skeleton.points.size(), 2u);  // pelvis, hip_r
  EXPECT_EQ(s.distal[1], -1);
  std::vector<fusion::RegionEstimate> regions(2);
  regions[1].motion = {Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY())), {0.1, 0.2, 0.3}};
  const auto points = fusion::skeleton_points(s, regions);
  const auto moved = fusion::region_motions_from_points(s, regions, points);
  EXPECT_TRUE(moved[1].rotation.isApprox(regions[1].motion.rotation));
  EXPECT_TRUE(moved[1].translation.isApprox(regions[1].motion.translation));
}

TEST(ModelSkeleton, ARootWithoutLandmarksIsANamedError) {
  auto m = model::make_phantom_model();
  m.regions[0].landmarks.clear();
  try {
    fusion::make_model_skeleton(m);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("root region pelvis has no landmarks"), std::string::npos) << e.what();
  }
}

}  // namespace
