// Scaling the phantom to a patient with a known non-uniform anatomy (femur 15 % longer,
// pelvis 10 % narrower, standing somewhere else in the lab): the three methods, the
// Laplacian's constraints, and bad landmark sets.
#include <geometry/aabb_tree.hpp>
#include <geometry/validation.hpp>
#include <model/phantom.hpp>
#include <scaling/phantom_patient.hpp>
#include <scaling/scaling.hpp>

#include <gtest/gtest.h>
#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <cmath>

namespace {

using namespace msk;
using Eigen::Matrix3d;
using Eigen::Vector3d;

using Truth = scaling::PhantomPatientTruth;

Truth truth_of(const model::PatientModel& atlas) { return scaling::phantom_patient_truth(atlas); }

scaling::PatientLandmarks patient_of(const model::PatientModel& atlas, const Truth& truth) {
  return scaling::phantom_patient_landmarks(atlas, truth);
}

const model::PatientModel& atlas() {
  static const model::PatientModel m = model::make_phantom_model();
  return m;
}

// Max distance between `got` and the truth of `rest` after the best rigid fit, over the
// bounding-box diagonal of the truth (the shape error once the known scaling is undone).
double shape_error(const geometry::VertexMatrix& rest, const geometry::VertexMatrix& got, const Truth& t,
                   const std::string& region) {
  Eigen::MatrixXd want(rest.rows(), 3);
  for (Eigen::Index i = 0; i < rest.rows(); ++i) want.row(i) = t.of(region, rest.row(i).transpose()).transpose();
  const Vector3d cw = want.colwise().mean(), cg = got.colwise().mean();
  const Matrix3d h = (Eigen::MatrixXd(got).rowwise() - cg.transpose()).transpose() * (want.rowwise() - cw.transpose());
  Eigen::JacobiSVD<Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix3d r = svd.matrixV() * svd.matrixU().transpose();
  if (r.determinant() < 0) {
    Matrix3d d = Matrix3d::Identity();
    d(2, 2) = -1;
    r = svd.matrixV() * d * svd.matrixU().transpose();
  }
  double worst = 0;
  for (Eigen::Index i = 0; i < got.rows(); ++i)
    worst = std::max(worst, (r * (got.row(i).transpose() - cg) + cw - want.row(i).transpose()).norm());
  const double diag = (want.colwise().maxCoeff() - want.colwise().minCoeff()).norm();
  return worst / diag;
}

// Muscle vertices inside a bone after scaling that were not inside before.
int64_t newly_inside(const model::PatientModel& before, const model::PatientModel& after) {
  int64_t n = 0;
  for (size_t b = 0; b < before.meshes.size(); ++b) {
    if (before.meshes[b].kind != model::PartKind::bone) continue;
    const geometry::AabbTree t0(before.meshes[b].mesh), t1(after.meshes[b].mesh);
    for (size_t m = 0; m < before.meshes.size(); ++m) {
      if (before.meshes[m].kind != model::PartKind::muscle) continue;
      for (Eigen::Index v = 0; v < before.meshes[m].mesh.vertex_count(); ++v)
        n += t1.side(after.meshes[m].mesh.vertices.row(v).transpose()) == geometry::Side::inside &&
             t0.side(before.meshes[m].mesh.vertices.row(v).transpose()) != geometry::Side::inside;
    }
  }
  return n;
}

TEST(ScalingPhantom, LaplacianMeetsTheTargetsAndKeepsShapes) {
  const Truth truth = truth_of(atlas());
  const auto result = scaling::scale_model(atlas(), patient_of(atlas(), truth), {.method = scaling::Method::laplacian});
  const auto& r = result.report;
  EXPECT_LE(r.landmark_max_m, 0.5e-3) << scaling::to_text(r);
  for (size_t m = 0; m < atlas().meshes.size(); ++m) {
    const auto& part = atlas().meshes[m];
    if (part.kind != model::PartKind::bone) continue;
    EXPECT_LE(shape_error(part.mesh.vertices, result.model.meshes[m].mesh.vertices, truth, part.region), 0.01)
        << part.name;
  }
  for (const auto& mc : r.muscles) EXPECT_LE(mc.attachment_drift_max_m, 0.5e-3) << mc.name;
  EXPECT_EQ(newly_inside(atlas(), result.model), 0);
  EXPECT_EQ(result.model.revision, atlas().revision + 1);
  // The femur is longer: the knee landmarks moved down by 15 % of their distance to the hip.
  const Vector3d hip = result.model.find_joint("hip_r")->centre;
  const auto* femur = result.model.find_region("femur_r");
  const auto* femur0 = atlas().find_region("femur_r");
  EXPECT_NEAR((femur->landmarks[2].position - hip).norm() / (femur0->landmarks[2].position - truth.hip).norm(), 1.15,
              0.02);
  for (const auto& part : result.model.meshes) {
    const auto report = geometry::validate(part.mesh, {.self_intersections = false});
    EXPECT_TRUE(report.closed_two_manifold()) << part.name;
  }
}

TEST(ScalingPhantom, WithoutInterSurfaceConstraintsMusclesPenetrate) {
  const Truth truth = truth_of(atlas());
  const auto patient = patient_of(atlas(), truth);
  scaling::ScalingOptions free{.method = scaling::Method::laplacian};
  free.laplacian.inter_surface = false;
  const auto with = scaling::scale_model(atlas(), patient, {.method = scaling::Method::laplacian});
  const auto without = scaling::scale_model(atlas(), patient, free);
  EXPECT_EQ(newly_inside(atlas(), with.model), 0);
  EXPECT_GT(newly_inside(atlas(), without.model), 0) << scaling::to_text(without.report);
}

TEST(ScalingPhantom, MarkerPairAndTpsScaleToo) {
  const Truth truth = truth_of(atlas());
  const auto patient = patient_of(atlas(), truth);
  for (const auto method : {scaling::Method::marker_pair, scaling::Method::thin_plate_spline}) {
    const auto result = scaling::scale_model(atlas(), patient, {.method = method});
    // Marker pairs are uniform per region: they cannot reach a non-uniform target exactly.
    EXPECT_LE(result.report.landmark_max_m, method == scaling::Method::marker_pair ? 0.03 : 0.002)
        << scaling::to_text(result.report);
    for (const auto& part : result.model.meshes)
      EXPECT_TRUE(geometry::validate(part.mesh, {.self_intersections = false}).closed_two_manifold()) << part.name;
  }
}

TEST(ScalingPhantom, MultiResolutionPathTransfersToFullResolution) {
  const Truth truth = truth_of(atlas());
  scaling::ScalingOptions o{.method = scaling::Method::laplacian};
  o.laplacian.multi_resolution = true;
  o.laplacian.decimation_ratio = 0.25;
  const auto result = scaling::scale_model(atlas(), patient_of(atlas(), truth), o);
  EXPECT_LT(result.report.vertices, 0.5 * static_cast<double>(result.model.meshes[0].mesh.vertex_count() +
                                                              result.model.meshes[1].mesh.vertex_count()));
  // The low-resolution anchors sit up to the decimation error away from the full ones.
  EXPECT_LE(result.report.landmark_max_m, 2.5e-3) << scaling::to_text(result.report);
  for (size_t m = 0; m < atlas().meshes.size(); ++m) {
    if (atlas().meshes[m].kind != model::PartKind::bone) continue;
    EXPECT_LE(shape_error(atlas().meshes[m].mesh.vertices, result.model.meshes[m].mesh.vertices, truth,
                          atlas().meshes[m].region),
              0.02);
  }
}

TEST(ScalingPhantom, BadLandmarkSetsAreNamed) {
  const auto good = patient_of(atlas(), truth_of(atlas()));
  auto expect_error = [&](scaling::PatientLandmarks p, const std::string& word) {
    try {
      (void)scaling::scale_model(atlas(), p, {.method = scaling::Method::marker_pair});
      ADD_FAILURE() << "accepted; expected an error naming " << word;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(word), std::string::npos) << e.what();
    }
  };
  auto unknown = good;
  unknown.landmarks[0].name = "NOT_A_LANDMARK";
  expect_error(unknown, "NOT_A_LANDMARK");
  auto twice = good;
  twice.landmarks.push_back(twice.landmarks[1]);
  expect_error(twice, twice.landmarks[1].name);
  auto nan = good;
  nan.landmarks[2].position.x() = std::nan("");
  expect_error(nan, nan.landmarks[2].name);
  // All femur landmarks on one line: no orientation can be found.
  auto line = good;
  for (auto& l : line.landmarks)
    if (l.name.rfind("RTH", 0) == 0 || l.name.rfind("RFC", 0) == 0 || l.name.find("Epi") != std::string::npos)
      l.position = line.find("HJC")->position + Vector3d(0, 0, -0.1 * static_cast<double>(l.name.size()));
  expect_error(line, "femur_r");
  // A mislabelled landmark far from where it should be is warned about by name.
  auto far = good;
  far.landmarks[0].position += Vector3d(0.2, 0, 0);
  const auto warned = scaling::scale_model(atlas(), far, {.method = scaling::Method::marker_pair});
  bool named = false;
  for (const auto& w : warned.report.warnings) named = named || w.find(far.landmarks[0].name) != std::string::npos;
  EXPECT_TRUE(named) << scaling::to_text(warned.report);
}

}  // namespace
