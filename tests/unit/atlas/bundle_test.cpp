// Model bundles: a whole model written and read back identical; hostile bytes rejected
// with the file named.
#include <atlas/bundle.hpp>
#include <io/error.hpp>
#include <model/phantom.hpp>

#include <gtest/gtest.h>

#include <filesystem>

namespace {

using namespace msk;

void expect_equal(const model::PatientModel& a, const model::PatientModel& b) {
  EXPECT_EQ(a.subject, b.subject);
  EXPECT_EQ(a.revision, b.revision);
  ASSERT_EQ(a.meshes.size(), b.meshes.size());
  for (size_t i = 0; i < a.meshes.size(); ++i) {
    EXPECT_EQ(a.meshes[i].name, b.meshes[i].name);
    EXPECT_EQ(a.meshes[i].mesh.vertices, b.meshes[i].mesh.vertices);
    EXPECT_EQ(a.meshes[i].mesh.triangles, b.meshes[i].mesh.triangles);
  }
  ASSERT_EQ(a.regions.size(), b.regions.size());
  for (size_t i = 0; i < a.regions.size(); ++i) {
    ASSERT_EQ(a.regions[i].landmarks.size(), b.regions[i].landmarks.size());
    for (size_t k = 0; k < a.regions[i].landmarks.size(); ++k) {
      EXPECT_EQ(a.regions[i].landmarks[k].name, b.regions[i].landmarks[k].name);
      EXPECT_EQ(a.regions[i].landmarks[k].position, b.regions[i].landmarks[k].position);
    }
  }
  ASSERT_EQ(a.muscles.size(), b.muscles.size());
  for (size_t i = 0; i < a.muscles.size(); ++i) {
    EXPECT_EQ(a.muscles[i].origin_area.size(), b.muscles[i].origin_area.size());
    EXPECT_EQ(a.muscles[i].lines.size(), b.muscles[i].lines.size());
    EXPECT_EQ(a.muscles[i].obstacles.size(), b.muscles[i].obstacles.size());
    EXPECT_EQ(a.muscles[i].fibre_template, b.muscles[i].fibre_template);
  }
  ASSERT_EQ(a.joints.size(), b.joints.size());
  EXPECT_EQ(a.joints[0].centre, b.joints[0].centre);
  EXPECT_EQ(a.joints[0].coordinates.size(), b.joints[0].coordinates.size());
}

TEST(Bundle, PhantomRoundTripsThroughAFile) {
  const auto phantom = model::make_phantom_model();
  const auto path = std::filesystem::temp_directory_path() / "msk-phantom-test.mskb";
  atlas::write_bundle(path, phantom);
  expect_equal(atlas::read_bundle(path), phantom);
  EXPECT_EQ(atlas::bundle_manifest_text(path), "");
  std::filesystem::remove(path);
}

TEST(Bundle, HostileBytesAreRejectedWithTheFileNamed) {
  const std::string good = atlas::serialize_bundle(model::make_phantom_model());
  for (size_t cut : {good.size() / 2, good.size() - 3, size_t{7}}) {
    try {
      (void)atlas::parse_bundle(good.substr(0, cut), "cut.mskb");
      ADD_FAILURE() << "truncated to " << cut << " bytes was accepted";
    } catch (const io::ParseError& e) {
      EXPECT_EQ(e.file(), "cut.mskb");
    }
  }
  EXPECT_THROW((void)atlas::parse_bundle(std::string("\xff\xff\xff\xff garbage", 12), "junk.mskb"), io::ParseError);
  EXPECT_THROW((void)atlas::read_bundle("/nonexistent/model.mskb"), io::IoError);
}

TEST(Bundle, OutOfRangeTriangleIsRejected) {
  auto phantom = model::make_phantom_model();
  phantom.meshes[0].mesh.triangles(3, 1) = 1'000'000;
  try {
    (void)atlas::parse_bundle(atlas::serialize_bundle(phantom), "bad.mskb");
    FAIL() << "accepted";
  } catch (const io::ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("triangle 3"), std::string::npos) << e.what();
  }
}

}  // namespace
