// The patient model on the bus: keyed transient-local parts with one revision, reassembled
// only when complete, across vendors; malformed parts are rejected and reported.
#include <harness/bus_fixture.hpp>

#include <model_bus/model_bus.hpp>
#include <model/phantom.hpp>
#include <model/wire_conversion.hpp>

#include <gtest/gtest.h>

namespace {

using namespace msk::testing;
using namespace msk::model;

using ModelOnBus = BusPairTest;

void expect_same_model(const PatientModel& got, const PatientModel& sent) {
  EXPECT_EQ(got.subject, sent.subject);
  EXPECT_EQ(got.revision, sent.revision);
  ASSERT_EQ(got.meshes.size(), sent.meshes.size());
  for (size_t i = 0; i < sent.meshes.size(); ++i) {
    EXPECT_EQ(got.meshes[i].name, sent.meshes[i].name);
    EXPECT_EQ(got.meshes[i].mesh.triangles, sent.meshes[i].mesh.triangles);
    // Vertices travel as float32: within half an ulp of 1 m.
    EXPECT_LT((got.meshes[i].mesh.vertices - sent.meshes[i].mesh.vertices).cwiseAbs().maxCoeff(), 1e-7);
  }
  ASSERT_EQ(got.muscles.size(), sent.muscles.size());
  for (size_t i = 0; i < sent.muscles.size(); ++i) {
    EXPECT_EQ(got.muscles[i].origin_area.size(), sent.muscles[i].origin_area.size());
    EXPECT_EQ(got.muscles[i].obstacles.size(), sent.muscles[i].obstacles.size());
  }
  ASSERT_EQ(got.joints.size(), 1u);
  EXPECT_EQ(got.joints[0].coordinates.size(), 3u);
  EXPECT_EQ(got.regions.size(), sent.regions.size());
}

TEST_P(ModelOnBus, LateJoinerAssemblesTheWholeModel) {
  const PatientModel phantom = make_phantom_model();
  ModelPublisher publisher(writer_side());
  publisher.publish(phantom);
  ModelAssembler assembler(reader_side());  // joins after publication
  auto model = assembler.wait(kWait);
  ASSERT_TRUE(model.has_value()) << "missing: " << (assembler.missing().empty() ? "" : assembler.missing().front());
  expect_same_model(*model, phantom);
  EXPECT_TRUE(assembler.missing().empty());
  EXPECT_TRUE(assembler.rejected().empty());
}

TEST_P(ModelOnBus, NewRevisionReplacesTheOld) {
  ModelPublisher publisher(writer_side());
  ModelAssembler assembler(reader_side());
  publisher.publish(make_phantom_model());
  ASSERT_TRUE(assembler.wait(kWait).has_value());
  publisher.publish(make_phantom_model({.revision = 2}));
  auto second = assembler.wait(kWait);
  ASSERT_TRUE(second.has_value());
  EXPECT_EQ(second->revision, 2u);
}

TEST_P(ModelOnBus, IncompleteModelReportsWhatIsMissing) {
  PatientModel phantom = make_phantom_model();
  bus::Writer<msk::wire::ModelInfo> info(writer_side(), topics::info, bus::QosProfile::model);
  bus::Writer<msk::wire::MeshPart> meshes(writer_side(), topics::meshes, bus::QosProfile::model);
  ModelAssembler assembler(reader_side());
  EXPECT_EQ(assembler.missing(), std::vector<std::string>{"model/info"});
  info.write(to_wire_info(phantom));
  meshes.write(to_wire(phantom.meshes[0], phantom));
  // A malformed part: a triangle pointing past the vertices.
  auto bad = to_wire(phantom.meshes[1], phantom);
  bad.triangles[5] = 1'000'000;
  meshes.write(bad);
  // Topics are not ordered with respect to each other: wait for the info, the good mesh
  // and the rejection to have arrived.
  const auto has = [](const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  };
  ASSERT_TRUE(wait_until(
      [&] {
        EXPECT_FALSE(assembler.poll().has_value());
        const auto m = assembler.missing();
        return !assembler.rejected().empty() && !has(m, "model/info") && !has(m, "mesh pelvis (revision 1)");
      },
      kWait));
  EXPECT_NE(assembler.rejected().back().find("femur_r"), std::string::npos) << assembler.rejected().back();
  const auto missing = assembler.missing();
  EXPECT_NE(std::find(missing.begin(), missing.end(), "mesh femur_r (revision 1)"), missing.end());
  EXPECT_NE(std::find(missing.begin(), missing.end(), "region pelvis (revision 1)"), missing.end());
  EXPECT_EQ(std::find(missing.begin(), missing.end(), "mesh pelvis (revision 1)"), missing.end());
}

INSTANTIATE_TEST_SUITE_P(AllVendorPairs, ModelOnBus, ::testing::ValuesIn(all_vendor_pairs()), vendor_pair_name);

}  // namespace
