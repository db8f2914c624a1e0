#pragma once
// Part-by-part comparison of two patient models for the atlas tests: exact (tolerance 0) or
// within `tol` metres / radians, with gtest failures naming the part that differs.
#include <model/patient_model.hpp>

#include <gtest/gtest.h>

namespace msk::test {

inline void expect_near(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol, const std::string& what) {
  EXPECT_LE((a - b).cwiseAbs().maxCoeff(), tol) << what << ": [" << a.transpose() << "] vs [" << b.transpose() << "]";
}

inline void expect_same_landmarks(const std::vector<model::Landmark>& a, const std::vector<model::Landmark>& b,
                                  double tol, const std::string& what) {
  ASSERT_EQ(a.size(), b.size()) << what;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].name, b[i].name) << what;
    EXPECT_EQ(a[i].motion_landmark, b[i].motion_landmark) << what << " " << a[i].name;
    expect_near(a[i].position, b[i].position, tol, what + " " + a[i].name);
  }
}

inline void expect_same_pose(const model::Pose& a, const model::Pose& b, double tol, const std::string& what) {
  EXPECT_LE(a.rotation.angularDistance(b.rotation), tol) << what;
  expect_near(a.translation, b.translation, tol, what);
}

inline void expect_same_model(const model::PatientModel& a, const model::PatientModel& b, double tol = 0) {
  EXPECT_EQ(a.subject, b.subject);
  ASSERT_EQ(a.regions.size(), b.regions.size());
  for (size_t i = 0; i < a.regions.size(); ++i) {
    const auto& ra = a.regions[i];
    const auto& rb = b.regions[i];
    EXPECT_EQ(ra.name, rb.name);
    EXPECT_EQ(ra.parent, rb.parent);
    expect_same_pose(ra.rest_pose, rb.rest_pose, tol, "region " + ra.name);
    expect_same_landmarks(ra.landmarks, rb.landmarks, tol, "region " + ra.name);
  }
  ASSERT_EQ(a.joints.size(), b.joints.size());
  for (size_t i = 0; i < a.joints.size(); ++i) {
    const auto& ja = a.joints[i];
    const auto& jb = b.joints[i];
    EXPECT_EQ(ja.name, jb.name);
    EXPECT_EQ(ja.kind, jb.kind) << ja.name;
    EXPECT_EQ(ja.parent_region, jb.parent_region) << ja.name;
    EXPECT_EQ(ja.child_region, jb.child_region) << ja.name;
    expect_near(ja.centre, jb.centre, tol, "joint " + ja.name);
    ASSERT_EQ(ja.coordinates.size(), jb.coordinates.size()) << ja.name;
    for (size_t k = 0; k < ja.coordinates.size(); ++k) {
      const auto& ca = ja.coordinates[k];
      const auto& cb = jb.coordinates[k];
      EXPECT_EQ(ca.name, cb.name);
      expect_near(ca.axis, cb.axis, tol, "axis of " + ca.name);
      EXPECT_NEAR(ca.range_min, cb.range_min, tol) << ca.name;
      EXPECT_NEAR(ca.range_max, cb.range_max, tol) << ca.name;
      EXPECT_NEAR(ca.rest_value, cb.rest_value, tol) << ca.name;
    }
  }
  ASSERT_EQ(a.meshes.size(), b.meshes.size());
  for (size_t i = 0; i < a.meshes.size(); ++i) {
    EXPECT_EQ(a.meshes[i].name, b.meshes[i].name);
    EXPECT_EQ(a.meshes[i].kind, b.meshes[i].kind) << a.meshes[i].name;
    EXPECT_EQ(a.meshes[i].region, b.meshes[i].region) << a.meshes[i].name;
    ASSERT_EQ(a.meshes[i].mesh.vertices.rows(), b.meshes[i].mesh.vertices.rows()) << a.meshes[i].name;
    EXPECT_LE((a.meshes[i].mesh.vertices - b.meshes[i].mesh.vertices).cwiseAbs().maxCoeff(), tol) << a.meshes[i].name;
    EXPECT_EQ(a.meshes[i].mesh.triangles, b.meshes[i].mesh.triangles) << a.meshes[i].name;
  }
  ASSERT_EQ(a.muscles.size(), b.muscles.size());
  for (size_t i = 0; i < a.muscles.size(); ++i) {
    const auto& ma = a.muscles[i];
    const auto& mb = b.muscles[i];
    const std::string what = "muscle " + ma.name;
    EXPECT_EQ(ma.name, mb.name);
    EXPECT_EQ(ma.mesh_part, mb.mesh_part) << what;
    EXPECT_EQ(ma.origin_region, mb.origin_region) << what;
    EXPECT_EQ(ma.insertion_region, mb.insertion_region) << what;
    expect_same_landmarks(ma.origin_area, mb.origin_area, tol, what + " origin");
    expect_same_landmarks(ma.insertion_area, mb.insertion_area, tol, what + " insertion");
    ASSERT_EQ(ma.lines.size(), mb.lines.size()) << what;
    for (size_t k = 0; k < ma.lines.size(); ++k) {
      EXPECT_EQ(ma.lines[k].name, mb.lines[k].name) << what;
      EXPECT_EQ(ma.lines[k].obstacles, mb.lines[k].obstacles) << what;
      ASSERT_EQ(ma.lines[k].points.size(), mb.lines[k].points.size()) << what;
      for (size_t p = 0; p < ma.lines[k].points.size(); ++p) {
        const auto& pa = ma.lines[k].points[p];
        const auto& pb = mb.lines[k].points[p];
        EXPECT_EQ(pa.region, pb.region) << what;
        EXPECT_EQ(pa.coordinate, pb.coordinate) << what;
        EXPECT_NEAR(pa.range_min, pb.range_min, tol) << what;
        EXPECT_NEAR(pa.range_max, pb.range_max, tol) << what;
        expect_near(pa.position, pb.position, tol, what + " line " + ma.lines[k].name);
      }
    }
    ASSERT_EQ(ma.obstacles.size(), mb.obstacles.size()) << what;
    for (size_t k = 0; k < ma.obstacles.size(); ++k) {
      EXPECT_EQ(ma.obstacles[k].name, mb.obstacles[k].name) << what;
      EXPECT_EQ(ma.obstacles[k].shape, mb.obstacles[k].shape) << what;
      EXPECT_EQ(ma.obstacles[k].quadrant, mb.obstacles[k].quadrant) << what;
      expect_same_pose(ma.obstacles[k].placement, mb.obstacles[k].placement, tol, what + " obstacle");
      expect_near(ma.obstacles[k].radii, mb.obstacles[k].radii, tol, what + " obstacle radii");
    }
    EXPECT_EQ(ma.fibre_template, mb.fibre_template) << what;
    EXPECT_EQ(ma.fibre_count, mb.fibre_count) << what;
    EXPECT_EQ(ma.fibre_segments, mb.fibre_segments) << what;
  }
}

}  // namespace msk::test
