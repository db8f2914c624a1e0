// Malformed .osim inputs, generated from the real models and from small synthetic documents:
// each must throw ParseError naming the file and the XML line, never crash.
#include <io/osim.hpp>

#include "model_test_support.hpp"

#include <gtest/gtest.h>

namespace msk::io {
namespace {

using model_test::bytes_of;
using model_test::expect_parse_error;
using model_test::line_at;
using model_test::replace_first;

constexpr const char* kName = "corpus.osim";

const model_test::MalformedCorpus kCorpus([](std::span<const std::byte> b, const std::string& n) { (void)parse_osim(b, n); },
                                         kName);

void expect_error_at(const std::string& text, uint64_t line, const char* contains = nullptr) {
  kCorpus.expect_error_at(text, line, contains);
}

class OsimMalformedLhdl : public model_test::DatasetText {
 protected:
  OsimMalformedLhdl() : DatasetText("lhdl-hip/LHDL_hip_r.osim") {}
};

TEST_F(OsimMalformedLhdl, Truncated) {
  for (const std::size_t keep : {std::size_t{0}, std::size_t{40}, text_.size() / 3, text_.size() / 2, text_.size() - 30}) {
    const std::string cut = text_.substr(0, keep);
    expect_parse_error([&] { (void)parse_osim(bytes_of(cut), kName); }, kName);
  }
}

TEST_F(OsimMalformedLhdl, MissingRequiredElements) {
  uint64_t line = 0;
  std::string t = replace_first(text_, "<mass>13.0926760095466</mass>", "", &line);
  expect_error_at(t, line_at(t, t.find("<Body name=\"pelvis\">")), "missing <mass>");
  t = replace_first(text_, "<parent_body>pelvis</parent_body>", "");
  expect_error_at(t, line_at(t, t.find("<CustomJoint name=\"hip_r\">")), "missing <parent_body>");
  t = replace_first(text_, "<location> 0.175033 0.296407 -0.318453</location>", "");
  expect_error_at(t, line_at(t, t.find("<PathPoint name=\"glut_max1_r orig\">")), "missing <location>");
  t = replace_first(text_, "<coordinate>hip_flexion_r</coordinate>", "");
  expect_error_at(t, line_at(t, t.find("<ConditionalPathPoint")), "coordinate");
  t = replace_first(text_, "<axis>0 0 1</axis>", "");
  expect_error_at(t, line_at(t, t.find("<TransformAxis name=\"rotation1\">")), "missing <axis>");
  t = replace_first(text_, "<Model name=", "<NotAModel name=");
  t = replace_first(t, "</Model>", "</NotAModel>");
  expect_error_at(t, 2, "missing <Model>");
}

TEST_F(OsimMalformedLhdl, BadNumbers) {
  uint64_t line = 0;
  std::string t = replace_first(text_, "<mass>13.0926760095466</mass>", "<mass>thirteen</mass>", &line);
  expect_error_at(t, line, "not a number");
  t = replace_first(text_, "<location> 0.175033 0.296407 -0.318453</location>", "<location> nan 0.2 0.3</location>", &line);
  expect_error_at(t, line, "non-finite");
  t = replace_first(text_, "<range>-2.5 2.5</range>", "<range>-inf 2.5</range>", &line);
  expect_error_at(t, line, "non-finite");
  t = replace_first(text_, "<range>-2.5 2.5</range>", "<range>-1e999 2.5</range>", &line);
  expect_error_at(t, line, "out of range");
  t = replace_first(text_, "<location> 0.175033 0.296407 -0.318453</location>", "<location> 0.1 0.2</location>", &line);
  expect_error_at(t, line, "expected 3 numbers");
  t = replace_first(text_, "<coefficients> 1 0</coefficients>", "<coefficients> 1 0 7</coefficients>", &line);
  expect_error_at(t, line, "expected 2 numbers");
  t = replace_first(text_, "<range>-2.5 2.5</range>", "<range>2.5 -2.5</range>", &line);
  expect_error_at(t, line, "minimum exceeds maximum");
  t = replace_first(text_, "<reverse>false</reverse>", "<reverse>maybe</reverse>", &line);
  expect_error_at(t, line, "not a boolean");
}

TEST_F(OsimMalformedLhdl, BadReferences) {
  uint64_t line = 0;
  const auto forces = text_.find("<ForceSet>");
  std::string t = replace_first(text_, "<body>pelvis</body>", "<body>nowhere</body>", &line, forces);
  expect_error_at(t, line, "unknown body");
  t = replace_first(text_, "<coordinate>hip_flexion_r</coordinate>", "<coordinate>no_such_q</coordinate>", &line);
  expect_error_at(t, line, "unknown coordinate");
  t = replace_first(text_, "<parent_body>pelvis</parent_body>", "<parent_body>spine</parent_body>");
  expect_error_at(t, line_at(t, t.find("<CustomJoint name=\"hip_r\">")), "unknown parent body");
  t = replace_first(text_, "<coordinates>hip_flexion_r</coordinates>", "<coordinates>knee</coordinates>");
  expect_error_at(t, line_at(t, t.find("<CustomJoint name=\"hip_r\">")), "does not have");
  t = replace_first(text_, "<Marker name=\"R_ASIS\">", "<Marker name=\"L_ASIS\">");
  expect_error_at(t, line_at(t, t.find("<MarkerSet>")), "duplicate marker");
}

TEST_F(OsimMalformedLhdl, BadXml) {
  uint64_t line = 0;
  std::string t = replace_first(text_, "</mass>", "</massive>", &line);
  expect_error_at(t, line, "malformed XML");
  t = replace_first(text_, "<Body name=\"pelvis\">", "<Body name=\"pelvis>", &line);
  expect_parse_error([&] { (void)parse_osim(bytes_of(t), kName); }, kName);
  t = text_;
  t[t.find("<credits>") + 20] = '\0';
  expect_error_at(t, line_at(t, t.find("<credits>")), "NUL");
}

TEST(OsimMalformed, SyntheticDocuments) {
  const std::string head = R"(<OpenSimDocument Version="40000"><Model name="m"><BodySet><objects>)";
  const std::string body = "<Body name=\"a\"><mass>1</mass></Body>";
  const std::string tail = "</objects></BodySet></Model></OpenSimDocument>";
  expect_error_at("<NotOpenSim/>", 1, "not an OpenSim document");
  expect_error_at("", 1);
  expect_error_at("<OpenSimDocument Version=\"4.0\"><Model/></OpenSimDocument>", 1, "Version");
  // A socket naming a frame that does not exist.
  expect_error_at(head + body + "</objects></BodySet><JointSet><objects>\n<PinJoint name=\"j\">\n"
                  "<socket_parent_frame>/ground</socket_parent_frame>\n<socket_child_frame>nowhere</socket_child_frame>"
                  "</PinJoint></objects></JointSet></Model></OpenSimDocument>",
                  4, "unknown frame");
  // Frames offset from each other in a cycle.
  expect_error_at(head + "<Body name=\"a\"><mass>1</mass><components>\n"
                  "<PhysicalOffsetFrame name=\"f\"><socket_parent>g</socket_parent></PhysicalOffsetFrame>"
                  "<PhysicalOffsetFrame name=\"g\"><socket_parent>f</socket_parent></PhysicalOffsetFrame>"
                  "</components><attached_geometry/></Body>" + tail + "<!-- -->", 0);
  expect_error_at(head + "<Body name=\"a\"><mass>1</mass><WrapObjectSet><objects>\n<WrapCone name=\"w\"/>"
                  "</objects></WrapObjectSet></Body>" + tail, 2, "unsupported wrap object");
  expect_error_at(head + "<Body name=\"a\"><mass>1</mass><WrapObjectSet><objects>\n<WrapCylinder name=\"w\">"
                  "<radius>0.1</radius></WrapCylinder></objects></WrapObjectSet></Body>" + tail, 2, "missing <length>");
  expect_error_at(head + "<Body name=\"a\"><mass>1</mass><WrapObjectSet><objects>\n<WrapSphere name=\"w\">"
                  "<radius>-0.1</radius></WrapSphere></objects></WrapObjectSet></Body>" + tail, 2, "must be positive");
  expect_error_at(head + body + "\n<Body name=\"a\"><mass>1</mass></Body>" + tail, 2, "duplicate body");
  // Deep nesting beyond what the XML parser accepts.
  std::string deep = "<OpenSimDocument>";
  for (int i = 0; i < 5000; ++i) deep += "<a>";
  expect_parse_error([&] { (void)parse_osim(bytes_of(deep), kName); }, kName);
  // Spline data of unequal lengths, a path with one point.
  const std::string joint = "</objects></BodySet><JointSet><objects><CustomJoint name=\"j\">"
                            "<socket_parent_frame>/ground</socket_parent_frame><socket_child_frame>/bodyset/a"
                            "</socket_child_frame><coordinates><Coordinate name=\"q\"/></coordinates><SpatialTransform>";
  std::string axes;
  for (const char* n : {"rotation1", "rotation2", "rotation3", "translation1", "translation2"}) {
    axes += std::string(R"(<TransformAxis name=")") + n +
            R"("><axis>1 0 0</axis><Constant name="function"><value>0</value></Constant></TransformAxis>)";
  }
  expect_error_at(head + body + joint + axes + "\n<TransformAxis name=\"translation3\"><axis>1 0 0</axis>"
                  "<SimmSpline name=\"function\"><x>0 1</x><y>0</y></SimmSpline></TransformAxis></SpatialTransform>"
                  "</CustomJoint></objects></JointSet></Model></OpenSimDocument>",
                  2, "x has 2 values but y has 1");
  expect_error_at(head + body + joint + axes + "</SpatialTransform>\n</CustomJoint></objects></JointSet></Model></OpenSimDocument>",
                  1, "translation3");
  expect_error_at(head + body + "</objects></BodySet><ForceSet><objects>\n<Thelen2003Muscle name=\"m\"><GeometryPath>"
                  "<PathPointSet><objects><PathPoint name=\"p\"><socket_parent_frame>/bodyset/a</socket_parent_frame>"
                  "<location>0 0 0</location></PathPoint></objects></PathPointSet></GeometryPath></Thelen2003Muscle>"
                  "</objects></ForceSet></Model></OpenSimDocument>",
                  2, "at least two points");
}

}  // namespace
}  // namespace msk::io
