// Fibre exports on a synthetic two-bone model: VTP polylines read back (points, lengths,
// strain), a .pvd series, and the .osim path actuators — minimal model and an extended 4.x
// document — read back with tinyxml2, the product's .osim reader and OpenSim's kinematics.
#include <atlas/osim_patient.hpp>
#include <fibres/export.hpp>
#include <io/osim.hpp>
#include <io/vtp.hpp>

#include <gtest/gtest.h>

#include "export_support.hpp"
#include "support/expect_invalid.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <cstdio>

namespace {

using namespace msk;
using export_test::straight_fibres;

model::Pose pose(double angle, const Eigen::Vector3d& axis, const Eigen::Vector3d& t) {
  return {Eigen::Quaterniond(Eigen::AngleAxisd(angle, axis.normalized())), t};
}

// Pelvis (root) and femur (its child), posed away from the model frame; two muscles.
model::PatientModel two_bones() {
  model::PatientModel m{.subject = "synthetic"};
  m.regions.push_back({.name = "pelvis", .rest_pose = pose(0.7, {1, 2, 3}, {0.1, 0.9, -0.2})});
  m.regions.push_back({.name = "femur", .parent = "pelvis", .rest_pose = pose(-2.1, {-1, 0.3, 2}, {0.2, 0.5, -0.4})});
  m.muscles.push_back({.name = "flexor", .origin_region = "pelvis", .insertion_region = "femur"});
  m.muscles.push_back({.name = "extensor", .origin_region = "femur", .insertion_region = "pelvis"});
  return m;
}

std::vector<fibres::MuscleFibres> fibres_of_both() {
  return {{"flexor", straight_fibres(3, 4, {0.1, 0.8, -0.1}, {0.2, 0.5, -0.4}, {0.01, 0, 0}), 0.0},
          {"extensor", straight_fibres(3, 4, {0.25, 0.45, -0.5}, {0.05, 0.85, -0.15}, {0, 0.01, 0}), -0.6}};
}

TEST(FibreVtp, PolylinesReadBackWithLengthsAndStrain) {
  export_test::TempDir tmp;
  const fibres::FibreFrame f = straight_fibres(3, 4, {0, 0, 0}, {0, 0, 0.2}, {0.01, 0, 0});
  const std::vector<double> rest = {0.1, 0.2, 0.25};
  fibres::write_fibres_vtp(tmp / "f.vtp", f, rest);
  const io::PolyLines back = io::read_vtp_lines(tmp / "f.vtp");
  ASSERT_EQ(back.points.rows(), 15);
  EXPECT_TRUE(back.points == f.points.transpose());
  ASSERT_EQ(back.lines.size(), 3U);
  EXPECT_EQ(back.lines[1], (std::vector<int64_t>{5, 6, 7, 8, 9}));
  ASSERT_EQ(back.cell_data.size(), 3U);
  EXPECT_EQ(back.cell_data[0].name, "length_m");
  EXPECT_EQ(back.cell_data[0].values, f.lengths);
  EXPECT_EQ(back.cell_data[1].values, rest);
  EXPECT_DOUBLE_EQ(back.cell_data[2].values[0], 1.0);
  EXPECT_DOUBLE_EQ(back.cell_data[2].values[2], -0.2);
  ASSERT_EQ(back.point_data.size(), 2U);
  EXPECT_EQ(back.point_data[0].values[7], 1.0);
  EXPECT_EQ(back.point_data[1].values[7], 0.5);
  fibres::write_fibres_vtp(tmp / "g.vtp", f, {}, {.compress = true});
  EXPECT_EQ(io::read_vtp_lines(tmp / "g.vtp").cell_data.size(), 1U);
}

TEST(FibreVtp, InconsistentFramesAreRefused) {
  fibres::FibreFrame f = straight_fibres(3, 4, {0, 0, 0}, {0, 0, 0.2}, {0.01, 0, 0});
  test_data::expect_invalid([&] { fibres::fibre_polylines(f, {0.1}); }, "rest lengths");
  test_data::expect_invalid([&] { fibres::fibre_polylines(f, {0.1, 0, 0.2}); }, "fibre 1");
  f.lengths.pop_back();
  test_data::expect_invalid([&] { fibres::fibre_polylines(f); }, "lengths");
  f = straight_fibres(3, 4, {0, 0, 0}, {0, 0, 0.2}, {0.01, 0, 0});
  f.segments = 5;
  test_data::expect_invalid([&] { fibres::fibre_polylines(f); }, "points for 3 fibres");
  f.segments = 4;
  f.points(1, 3) = std::nan("");
  test_data::expect_invalid([&] { fibres::fibre_polylines(f); }, "not finite");
}

TEST(FibreVtp, SeriesListsEveryFrame) {
  export_test::TempDir tmp;
  fibres::FibreSeries series(tmp / "out", "flexor", {0.2, 0.2});
  for (int i = 0; i < 3; ++i)
    series.add(static_cast<uint64_t>(i), i / 100.0,
               straight_fibres(2, 3, {0, 0, 0}, {0, 0, 0.2 + 0.01 * i}, {0.01, 0, 0}));
  const auto pvd = series.finish();
  EXPECT_EQ(pvd, tmp / "out" / "flexor.pvd");
  const auto entries = io::read_pvd(pvd);
  ASSERT_EQ(entries.size(), 3U);
  EXPECT_EQ(entries[2].file, std::filesystem::path("flexor") / "2.vtp");
  EXPECT_DOUBLE_EQ(entries[2].timestep, 0.02);
  const io::PolyLines last = io::read_vtp_lines(tmp / "out" / entries[2].file);
  EXPECT_NEAR(last.cell_data[2].values[1], 0.1, 1e-12);  // strain 0.22 / 0.2 - 1
  test_data::expect_invalid([&] { fibres::FibreSeries(tmp / "s", ""); }, "muscle name");
}

// Checks every actuator of `path` against the fibres, by the blending rule.
void expect_actuators(const std::filesystem::path& path, const model::PatientModel& m,
                      const std::vector<fibres::MuscleFibres>& muscles, std::size_t others) {
  const auto actuators = export_test::file_actuators(path);
  EXPECT_EQ(actuators.size(), 6U + others);
  for (const auto& mf : muscles) {
    const model::Muscle* muscle = m.find_muscle(mf.muscle);
    for (int f = 0; f < mf.rest.fibres; ++f) {
      SCOPED_TRACE(fibres::fibre_actuator_name(mf.muscle, f));
      const auto it = actuators.find(fibres::fibre_actuator_name(mf.muscle, f));
      ASSERT_NE(it, actuators.end());
      export_test::expect_fibre(it->second, mf.rest, f, mf.blending_parameter, *m.find_region(muscle->origin_region),
                                *m.find_region(muscle->insertion_region));
    }
  }
}

TEST(FibreOsim, MinimalModelPlacesEveryPointOnItsBone) {
  export_test::TempDir tmp;
  const model::PatientModel m = two_bones();
  fibres::write_fibres_osim(tmp / "min.osim", m, fibres_of_both());
  expect_actuators(tmp / "min.osim", m, fibres_of_both(), 0);
  EXPECT_EQ(fibres::fibre_actuator_name("flexor", 2), "flexor_fibre002");
  // The product's reader, then OpenSim's forward kinematics at the default pose: the welded
  // bodies sit at the region rest poses, so body pose · location is the fibre point again.
  const io::OsimModel osim = io::read_osim(tmp / "min.osim");
  ASSERT_EQ(osim.muscles.size(), 6U);
  EXPECT_EQ(osim.muscles[0].type, "PathActuator");
  EXPECT_EQ(osim.joints[1].type, "WeldJoint");
  const auto poses = atlas::osim_body_poses(osim, atlas::osim_coordinate_values(osim));
  const fibres::MuscleFibres extensor = fibres_of_both()[1];
  const io::osim::Muscle& last = osim.muscles[5];  // extensor_fibre002
  ASSERT_EQ(last.name, "extensor_fibre002");
  for (int k = 0; k <= 4; ++k) {
    const auto& p = last.path_points[static_cast<std::size_t>(k)];
    EXPECT_LT((poses.at(p.body) * p.location - extensor.rest.point(2, k)).norm(), 1e-9) << "point " << k;
  }
  EXPECT_EQ(last.path_points[0].body, "femur");   // origin
  EXPECT_EQ(last.path_points[2].body, "femur");   // w(0.5) = 0.65 with a = -0.6
  EXPECT_EQ(last.path_points[3].body, "pelvis");  // w(0.75) = 0.3625
}

TEST(FibreOsim, ExtendsA4xDocumentKeepingItsMuscles) {
  export_test::TempDir tmp;
  model::PatientModel m = two_bones();
  // The base: the minimal model of the same regions with one muscle of its own.
  io::OsimModel base = io::read_osim([&] {
    fibres::write_fibres_osim(tmp / "seed.osim", m, {});
    return tmp / "seed.osim";
  }());
  base.muscles.push_back(
      {.name = "own", .path_points = {{.name = "a", .body = "pelvis"}, {.name = "b", .body = "femur"}}});
  io::write_osim(tmp / "base.osim", base);
  m.source = (tmp / "base.osim").string();  // found as the model's source
  fibres::write_fibres_osim(tmp / "ext.osim", m, fibres_of_both());
  expect_actuators(tmp / "ext.osim", m, fibres_of_both(), 0);
  const io::OsimModel back = io::read_osim(tmp / "ext.osim");
  ASSERT_EQ(back.muscles.size(), 7U);
  EXPECT_EQ(back.muscles[0].name, "own");
  EXPECT_EQ(back.muscles[0].type, "Millard2012EquilibriumMuscle");
  EXPECT_EQ(back.bodies, base.bodies);
  EXPECT_EQ(back.joints, base.joints);
  EXPECT_EQ(back.muscles[3].path_points[4].body, "femur");
  // minimal_model ignores the source.
  fibres::write_fibres_osim(tmp / "min.osim", m, fibres_of_both(), {.minimal_model = true});
  EXPECT_EQ(io::read_osim(tmp / "min.osim").muscles.size(), 6U);
}

TEST(FibreOsim, RefusalsNameTheMuscleOrRegion) {
  export_test::TempDir tmp;
  const auto out = tmp / "x.osim";
  model::PatientModel m = two_bones();
  auto muscles = fibres_of_both();
  muscles[0].muscle = "ghost";
  test_data::expect_invalid([&] { fibres::write_fibres_osim(out, m, muscles); }, "muscle 'ghost' is not in the model");
  muscles = fibres_of_both();
  muscles.push_back(muscles[0]);
  test_data::expect_invalid([&] { fibres::write_fibres_osim(out, m, muscles); }, "'flexor' is listed twice");
  muscles = fibres_of_both();
  muscles[1].blending_parameter = 1.5;
  test_data::expect_invalid([&] { fibres::write_fibres_osim(out, m, muscles); }, "muscle 'extensor'");
  muscles = fibres_of_both();
  muscles[1].rest.points.conservativeResize(3, 14);
  test_data::expect_invalid([&] { fibres::write_fibres_osim(out, m, muscles); }, "14 points for 3 fibres");
  test_data::expect_invalid([&] { fibres::write_fibres_osim(out, m, fibres_of_both(), {.optimal_force = 0}); },
                            "optimal_force");
  m.muscles[1].insertion_region = "tibia";
  test_data::expect_invalid([&] { fibres::write_fibres_osim(out, m, fibres_of_both()); }, "region named 'tibia'");
  m = two_bones();
  m.regions[1].parent = "sacrum";
  test_data::expect_invalid([&] { fibres::write_fibres_osim(out, m, fibres_of_both()); }, "region 'femur'");
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(FibreOsim, BaseDocumentRefusals) {
  export_test::TempDir tmp;
  const auto out = tmp / "x.osim";
  model::PatientModel m = two_bones();
  fibres::write_fibres_osim(tmp / "base.osim", m, {fibres_of_both()[0]});
  const fibres::OsimExportOptions with_base{.base_document = tmp / "base.osim"};
  test_data::expect_invalid([&] { fibres::write_fibres_osim(out, m, fibres_of_both(), with_base); },
                            "'flexor_fibre000': a force of that name");
  m.regions[1].name = "thigh";
  m.muscles[1].origin_region = "thigh";
  test_data::expect_invalid([&] { fibres::write_fibres_osim(out, m, {fibres_of_both()[1]}, with_base); },
                            "region 'thigh' has no body");
  EXPECT_THROW(fibres::write_fibres_osim(out, two_bones(), {}, {.base_document = tmp / "none.osim"}), io::IoError);
  {
    std::FILE* f = std::fopen((tmp / "bad.osim").string().c_str(), "w");
    std::fputs("<?xml version=\"1.0\"?>\n<VTKFile/>\n", f);
    std::fclose(f);
  }
  try {
    fibres::write_fibres_osim(out, two_bones(), {}, {.base_document = tmp / "bad.osim"});
    ADD_FAILURE() << "accepted";
  } catch (const io::ParseError& e) {
    EXPECT_EQ(e.where(), 2U);
  }
  EXPECT_THROW(fibres::write_fibres_osim("/nonexistent-dir/x.osim", two_bones(), {}), io::IoError);
}

}  // namespace
