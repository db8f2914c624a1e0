// The ConstraintSet of an .osim: coordinate couplers read in full (4.x isEnforced and 3.x
// isDisabled, the function by property element or by name), other classes kept by name and
// class, a coupler without its coordinates or function a ParseError at its line.
#include <io/osim.hpp>

#include "model_test_support.hpp"

#include <gtest/gtest.h>

namespace msk::io {
namespace {

using model_test::bytes_of;
using model_test::expect_parse_error;

const std::string kHead =
    "<OpenSimDocument Version=\"40000\"><Model name=\"m\"><BodySet><objects><Body name=\"a\"><mass>1</mass></Body>"
    "</objects></BodySet><ConstraintSet name=\"constraintset\"><objects>\n";
const std::string kTail = "</objects></ConstraintSet></Model></OpenSimDocument>";

OsimModel parse(const std::string& constraints) { return parse_osim(bytes_of(kHead + constraints + kTail), "c.osim"); }

TEST(OsimConstraints, CouplersAreReadWithTheirFunctionAndOtherClassesByName) {
  const auto m = parse(
      "<CoordinateCouplerConstraint name=\"knee_beta\"><isEnforced>true</isEnforced>"
      "<coupled_coordinates_function><SimmSpline><x>0 1 2</x><y>0 0.5 2</y></SimmSpline></coupled_coordinates_function>"
      "<independent_coordinate_names>knee_angle_r</independent_coordinate_names>"
      "<dependent_coordinate_name>knee_angle_r_beta</dependent_coordinate_name><scale_factor>2</scale_factor>"
      "</CoordinateCouplerConstraint>\n"
      "<CoordinateCouplerConstraint name=\"off\"><isDisabled>true</isDisabled>"
      "<LinearFunction name=\"coupled_coordinates_function\"><coefficients>0.5 0</coefficients></LinearFunction>"
      "<independent_coordinate_names>a</independent_coordinate_names>"
      "<dependent_coordinate_name>b</dependent_coordinate_name></CoordinateCouplerConstraint>\n"
      "<WeldConstraint name=\"hand\"><isEnforced>false</isEnforced></WeldConstraint>\n");
  ASSERT_EQ(m.constraints.size(), 3u);
  const auto& k = m.constraints[0];
  EXPECT_EQ(k.name, "knee_beta");
  EXPECT_EQ(k.class_name, "CoordinateCouplerConstraint");
  EXPECT_TRUE(k.enforced);
  EXPECT_EQ(k.independent_coordinates, std::vector<std::string>{"knee_angle_r"});
  EXPECT_EQ(k.dependent_coordinate, "knee_angle_r_beta");
  EXPECT_EQ(k.function.type, osim::FunctionType::simm_spline);
  EXPECT_EQ(k.function.x, (std::vector<double>{0, 1, 2}));
  EXPECT_DOUBLE_EQ(k.scale_factor, 2);
  EXPECT_FALSE(m.constraints[1].enforced);  // 3.x isDisabled
  EXPECT_EQ(m.constraints[1].function.type, osim::FunctionType::linear_function);
  EXPECT_EQ(m.constraints[2].class_name, "WeldConstraint");
  EXPECT_FALSE(m.constraints[2].enforced);
}

TEST(OsimConstraints, ACouplerWithoutItsPartsIsAnErrorAtItsLine) {
  const auto refused = [](const std::string& constraint, const char* part) {
    const std::string message =
        expect_parse_error([&] { (void)parse_osim(bytes_of(kHead + constraint + kTail), "c.osim"); }, "c.osim", 2);
    EXPECT_NE(message.find(part), std::string::npos) << message;
  };
  refused(
      "<CoordinateCouplerConstraint name=\"k\"><dependent_coordinate_name>b</dependent_coordinate_name>"
      "</CoordinateCouplerConstraint>",
      "independent_coordinate_names");
  refused(
      "<CoordinateCouplerConstraint name=\"k\"><independent_coordinate_names>a</independent_coordinate_names>"
      "<dependent_coordinate_name>b</dependent_coordinate_name></CoordinateCouplerConstraint>",
      "coupled_coordinates_function");
}

}  // namespace
}  // namespace msk::io
