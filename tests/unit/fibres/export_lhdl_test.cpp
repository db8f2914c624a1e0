// The .osim export on the LHDL hip: synthetic fibres (area centroid to area centroid) of two
// muscles added to LHDL_hip_r.osim (OpenSim 3.x): the document keeps its bodies and muscles,
// the actuators use the 3.x spelling, every point lands back on its fibre point, and the file
// is still read by the product's .osim readers.
#include <atlas/manifest.hpp>
#include <atlas/osim_patient.hpp>
#include <fibres/export.hpp>
#include <fibres/kinematic.hpp>
#include <io/osim.hpp>

#include <gtest/gtest.h>

#include "export_support.hpp"
#include "support/data_root.hpp"
#include "support/lhdl_model.hpp"

#include <cstdint>
#include <cstdio>
#include <filesystem>

namespace {

using namespace msk;
namespace fs = std::filesystem;

fs::path lhdl_osim() { return test_data::data_root() / "lhdl-hip" / "LHDL_hip_r.osim"; }

Eigen::Vector3d centroid(const std::vector<model::Landmark>& area) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& l : area) c += l.position;
  return c / static_cast<double>(area.size());
}

// Three straight fibres from the origin area's centroid to the insertion area's, 5 mm apart.
fibres::MuscleFibres synthetic(const std::string& name) {
  const model::Muscle& m = *test_data::lhdl_model().find_muscle(name);
  return {name, export_test::straight_fibres(3, 4, centroid(m.origin_area), centroid(m.insertion_area), {0.005, 0, 0}),
          fibres::seed_blending_parameter(name)};
}

TEST(FibreOsimLhdl, RegionFramesAreTheOsimBodyFrames) {
  // The export's precondition on this atlas: a line of action's points, taken into their
  // region's frame, are the .osim path points' locations in their bodies.
  const io::OsimModel osim = io::read_osim(lhdl_osim());
  int checked = 0;
  for (const auto& muscle : test_data::lhdl_model().muscles)
    for (const auto& line : muscle.lines) {
      const io::osim::Muscle* source = osim.find_muscle(line.name);
      ASSERT_NE(source, nullptr) << line.name;
      ASSERT_EQ(source->path_points.size(), line.points.size()) << line.name;
      for (std::size_t i = 0; i < line.points.size(); ++i, ++checked) {
        const auto& p = line.points[i];
        EXPECT_EQ(p.region, source->path_points[i].body);
        const Eigen::Vector3d local = test_data::lhdl_model().find_region(p.region)->rest_pose.inverse() * p.position;
        EXPECT_LT((local - source->path_points[i].location).norm(), 1e-9) << line.name << " point " << i;
      }
    }
  EXPECT_GT(checked, 20);
}

TEST(FibreOsimLhdl, ActuatorsAppendedToThe3xDocument) {
  export_test::TempDir tmp;
  const std::vector<fibres::MuscleFibres> muscles = {synthetic("gluteus_maximus_r"), synthetic("iliacus_r")};
  const fs::path out = tmp / "lhdl_fibres.osim";
  fibres::write_fibres_osim(out, test_data::lhdl_model(), muscles, {.base_document = lhdl_osim()});

  tinyxml2::XMLDocument doc;
  ASSERT_EQ(doc.LoadFile(out.string().c_str()), tinyxml2::XML_SUCCESS);
  EXPECT_EQ(doc.RootElement()->IntAttribute("Version"), 30000);
  const auto* first = doc.RootElement()
                          ->FirstChildElement("Model")
                          ->FirstChildElement("ForceSet")
                          ->FirstChildElement("objects")
                          ->FirstChildElement("PathActuator");
  ASSERT_NE(first, nullptr);
  const auto* point = first->FirstChildElement("GeometryPath")
                          ->FirstChildElement("PathPointSet")
                          ->FirstChildElement("objects")
                          ->FirstChildElement("PathPoint");
  EXPECT_NE(point->FirstChildElement("body"), nullptr) << "3.x spelling";
  EXPECT_EQ(point->FirstChildElement("socket_parent_frame"), nullptr);

  const auto actuators = export_test::file_actuators(out);
  ASSERT_EQ(actuators.size(), 6U);
  for (const auto& mf : muscles)
    for (int f = 0; f < 3; ++f) {
      SCOPED_TRACE(fibres::fibre_actuator_name(mf.muscle, f));
      export_test::expect_fibre(actuators.at(fibres::fibre_actuator_name(mf.muscle, f)), mf.rest, f,
                                mf.blending_parameter, *test_data::lhdl_model().find_region("pelvis"),
                                *test_data::lhdl_model().find_region("femur_r"));
    }

  // The product's readers still take the file: the .osim reader (the original muscles first,
  // bodies and joints unchanged) and the patient model built from it.
  const io::OsimModel before = io::read_osim(lhdl_osim());
  const io::OsimModel after = io::read_osim(out);
  EXPECT_EQ(after.bodies, before.bodies);
  EXPECT_EQ(after.joints, before.joints);
  ASSERT_EQ(after.muscles.size(), before.muscles.size() + 6);
  for (std::size_t i = 0; i < before.muscles.size(); ++i) EXPECT_EQ(after.muscles[i], before.muscles[i]);
  const io::osim::Muscle& fibre = after.muscles.back();
  EXPECT_EQ(fibre.name, "iliacus_r_fibre002");
  EXPECT_EQ(fibre.type, "PathActuator");
  EXPECT_EQ(fibre.path_points.size(), 5U);
  const model::PatientModel reread = atlas::patient_model_from_osim(out);
  EXPECT_EQ(reread.regions.size(), 2U);
  std::printf("LHDL .osim with %zu fibre actuators: %ju bytes (source %ju)\n", actuators.size(),
              static_cast<uintmax_t>(fs::file_size(out)), static_cast<uintmax_t>(fs::file_size(lhdl_osim())));
}

TEST(FibreOsimLhdl, WithoutABaseTheModelIsMinimal) {
  // The manifest is the model's source, not an .osim: the minimal model is written.
  export_test::TempDir tmp;
  fibres::write_fibres_osim(tmp / "min.osim", test_data::lhdl_model(), {synthetic("psoas_r")});
  const io::OsimModel osim = io::read_osim(tmp / "min.osim");
  EXPECT_EQ(osim.document_version, 40000);
  ASSERT_EQ(osim.bodies.size(), 2U);
  ASSERT_EQ(osim.muscles.size(), 3U);
  EXPECT_EQ(osim.muscles[0].path_points.front().body, "pelvis");
  EXPECT_EQ(osim.muscles[0].path_points.back().body, "femur_r");
}

}  // namespace
