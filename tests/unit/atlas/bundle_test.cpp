// Model bundles: a whole model written and read back identical; hostile bytes rejected
// with the file named.
#include <atlas/bundle.hpp>
#include <io/error.hpp>
#include <model/phantom.hpp>

#include "model_equal.hpp"

#include <gtest/gtest.h>

#include <filesystem>

namespace {

using namespace msk;

TEST(Bundle, PhantomRoundTripsThroughAFile) {
  const auto phantom = model::make_phantom_model();
  const auto path = std::filesystem::temp_directory_path() / "msk-phantom-test.mskb";
  atlas::write_bundle(path, phantom);
  test::expect_same_model(atlas::read_bundle(path), phantom);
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
