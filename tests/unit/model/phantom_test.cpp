// The built-in phantom: closed outward surfaces, attachments on the bones, a rigid,
// deterministic walking trial whose markers follow the ground-truth poses.
#include <model/kinematics.hpp>
#include <model/phantom.hpp>

#include <gtest/gtest.h>

#include <map>
#include <numbers>

namespace {

using namespace msk::model;

/// Every edge used exactly twice, once in each direction: closed, consistently oriented 2-manifold.
bool closed_and_oriented(const msk::geometry::TriangleMesh& m) {
  std::map<std::pair<int, int>, int> directed;
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k) ++directed[{m.triangles(t, k), m.triangles(t, (k + 1) % 3)}];
  for (const auto& [e, n] : directed)
    if (n != 1 || directed.count({e.second, e.first}) != 1) return false;
  return true;
}

double volume(const msk::geometry::TriangleMesh& m) {
  double v = 0;
  for (Eigen::Index t = 0; t < m.triangles.rows(); ++t) {
    const Eigen::Vector3d a = m.vertices.row(m.triangles(t, 0)), b = m.vertices.row(m.triangles(t, 1)),
                          c = m.vertices.row(m.triangles(t, 2));
    v += a.dot(b.cross(c)) / 6;
  }
  return v;
}

TEST(Phantom, SurfacesAreClosedAndOutward) {
  const PatientModel model = make_phantom_model();
  ASSERT_EQ(model.meshes.size(), 5u);  // pelvis, femur, three muscles
  for (const auto& part : model.meshes) {
    SCOPED_TRACE(part.name);
    EXPECT_NO_THROW(part.mesh.check());
    EXPECT_TRUE(closed_and_oriented(part.mesh));
    EXPECT_GT(volume(part.mesh), 0.0);
  }
  const double analytic = 4.0 / 3.0 * std::numbers::pi * 0.09 * 0.15 * 0.07;
  EXPECT_NEAR(volume(model.find_mesh("pelvis")->mesh), analytic, 0.03 * analytic);
}

TEST(Phantom, AttachmentAreasLieOnTheirBones) {
  const PatientModel model = make_phantom_model();
  const Eigen::Vector3d centre(0, 0, 1.0), radii(0.09, 0.15, 0.07);
  const Eigen::Vector3d hjc = model.find_joint("hip_r")->centre;
  const Eigen::Vector3d knee(0.0, -0.10, 0.48);
  for (const auto& muscle : model.muscles) {
    SCOPED_TRACE(muscle.name);
    ASSERT_FALSE(muscle.origin_area.empty());
    for (const auto& l : muscle.origin_area)  // on the pelvis ellipsoid
      EXPECT_NEAR((l.position - centre).cwiseQuotient(radii).norm(), 1.0, 1e-12);
    for (const auto& l : muscle.insertion_area) {  // on the femur shaft, radius 25 mm
      const Eigen::Vector3d w = (knee - hjc).normalized();
      const Eigen::Vector3d d = l.position - hjc;
      EXPECT_NEAR((d - d.dot(w) * w).norm(), 0.025, 1e-12);
    }
    ASSERT_EQ(muscle.lines.size(), 1u);
    EXPECT_EQ(muscle.lines[0].points.front().region, "pelvis");
    EXPECT_EQ(muscle.lines[0].points.back().region, "femur_r");
  }
  EXPECT_EQ(model.find_muscle("iliopsoas_r")->obstacles.size(), 1u);
}

TEST(Phantom, IsDeterministic) {
  const auto a = make_phantom_model(), b = make_phantom_model();
  ASSERT_EQ(a.meshes.size(), b.meshes.size());
  for (size_t i = 0; i < a.meshes.size(); ++i) EXPECT_EQ(a.meshes[i].mesh.vertices, b.meshes[i].mesh.vertices);
  const auto ta = make_phantom_trial(a, {.marker_noise_m = 0.001}), tb = make_phantom_trial(b, {.marker_noise_m = 0.001});
  EXPECT_EQ(ta.positions, tb.positions);
}

TEST(Phantom, MarkersFollowTheGroundTruthPoses) {
  const PatientModel model = make_phantom_model();
  const PhantomTrial trial = make_phantom_trial(model);
  ASSERT_EQ(trial.marker_names.size(), 8u);
  ASSERT_EQ(trial.positions.size(), 240u);
  const Joint& hip = *model.find_joint("hip_r");
  for (size_t f = 0; f < trial.positions.size(); f += 17) {
    const Pose& pelvis = trial.region_motion[f][0];
    const Pose& femur = trial.region_motion[f][1];
    size_t m = 0;
    for (const auto& region : model.regions)
      for (const auto& l : region.landmarks) {
        if (!l.motion_landmark) continue;
        const Pose& pose = region.name == "pelvis" ? pelvis : femur;
        EXPECT_LT((trial.positions[f][m] - pose * l.position).norm(), 1e-12);
        ++m;
      }
    // The hip centre moves with both segments: the joint holds.
    EXPECT_LT((pelvis * hip.centre - femur * hip.centre).norm(), 1e-12);
    const Pose relative = pelvis.inverse() * femur;
    const Pose expected = joint_motion(hip, trial.hip_coordinates[f]);
    EXPECT_LT(relative.rotation.angularDistance(expected.rotation), 1e-12);
  }
  // Walking: the pelvis centre travels forward at 1.2 m/s.
  const Eigen::Vector3d centre(0, 0, 1.0);
  EXPECT_NEAR((trial.region_motion.back()[0] * centre - trial.region_motion.front()[0] * centre).x(),
              1.2 * trial.times_s.back(), 1e-9);
}

TEST(Phantom, GapsAreInvalidMarkers) {
  const auto trial = make_phantom_trial(make_phantom_model(), {.gap_every = 10});
  size_t invalid = 0;
  for (const auto& frame : trial.valid)
    for (bool v : frame) invalid += v ? 0 : 1;
  EXPECT_EQ(invalid, 24u);  // one marker every 10th of 240 frames
}

TEST(Kinematics, HipFlexionMovesTheKneeForward) {
  const auto model = make_phantom_model();
  const Joint& hip = *model.find_joint("hip_r");
  const Eigen::Vector3d knee(0.0, -0.10, 0.48);
  const std::vector<double> zero{0, 0, 0}, flexed{0.5, 0, 0}, adducted{0, 0.3, 0};
  EXPECT_LT((joint_motion(hip, zero) * knee - knee).norm(), 1e-15);
  EXPECT_GT((joint_motion(hip, flexed) * knee).x(), knee.x() + 0.1);
  EXPECT_GT((joint_motion(hip, adducted) * knee).y(), knee.y() + 0.05);  // towards the midline (+y)
  EXPECT_THROW(joint_motion(hip, std::vector<double>{1.0}), std::invalid_argument);
}

}  // namespace
