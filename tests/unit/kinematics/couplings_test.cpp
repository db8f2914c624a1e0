// Coordinate couplers (OpenSim's CoordinateCouplerConstraint) in inverse kinematics, on the
// gait2392 subject01 walk with a coupler added to its .osim: lumbar_rotation follows
// pelvis_rotation through a spline. Strictly enforced (constraint weight infinity) the coupled
// coordinate is exactly the coupler's value in every frame and each frame is a minimum over
// the free coordinates; with the setup's finite weight (20) it is a weighted goal, nearly
// met; constraints the kinematics cannot enforce are named errors.
#include <io/ik_setup.hpp>
#include <io/osim.hpp>
#include <io/trc.hpp>
#include <kinematics/ik_tasks.hpp>
#include <kinematics/inverse.hpp>
#include <kinematics/multibody.hpp>

#include "support/data_root.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>

namespace {

namespace k = msk::kinematics;
namespace io = msk::io;
using msk::test_data::data_root;

const char* kCoupler =
    "<CoordinateCouplerConstraint name=\"trunk_counter_rotation\"><isEnforced>true</isEnforced>"
    "<coupled_coordinates_function><SimmSpline><x>-1 -0.2 0 0.2 1</x><y>0.6 0.1 0 -0.12 -0.5</y></SimmSpline>"
    "</coupled_coordinates_function><independent_coordinate_names>pelvis_rotation</independent_coordinate_names>"
    "<dependent_coordinate_name>lumbar_rotation</dependent_coordinate_name><scale_factor>1</scale_factor>"
    "</CoordinateCouplerConstraint>";

/// subject01_simbody.osim with `constraints` in its (empty) ConstraintSet.
io::OsimModel gait2392_with(const std::string& constraints) {
  std::ifstream in(data_root() / "gait2392-subject01" / "subject01_simbody.osim", std::ios::binary);
  std::stringstream text;
  text << in.rdbuf();
  std::string s = text.str();
  const std::string empty = "<ConstraintSet name=\"constraintset\">\n\t\t\t<objects />";
  const auto at = s.find(empty);
  EXPECT_NE(at, std::string::npos);
  s.replace(at, empty.size(), "<ConstraintSet name=\"constraintset\"><objects>" + constraints + "</objects>");
  return io::parse_osim(std::as_bytes(std::span(s.data(), s.size())), "gait2392 with a coupler");
}

struct Solved {
  double worst_coupling = 0;  // |q_dep - f(q_ind)| over the frames
  int frames = 0, converged = 0, not_minimal = 0;
};

Solved solve_walk(const k::Multibody& mb, double constraint_weight) {
  const auto dir = data_root() / "gait2392-subject01";
  const auto setup = io::read_ik_setup(dir / "subject01_Setup_IK.xml");
  const auto trial = io::read_trc(dir / "subject01_walk1.trc").trial;
  const auto tasks = k::ik_tasks(mb, &setup, trial.marker_names);
  k::InverseKinematics ik(mb, tasks.markers, tasks.coordinates,
                          {.accuracy = setup.accuracy, .constraint_weight = constraint_weight});
  const auto& coupling = mb.couplings().at(0);
  std::vector<Eigen::Vector3d> p(tasks.markers.size());
  std::vector<uint8_t> v(tasks.markers.size());
  Solved out;
  for (Eigen::Index f = 30; f < 151; f += 4) {
    for (size_t i = 0; i < p.size(); ++i) {
      p[i] = trial.position(f, static_cast<Eigen::Index>(tasks.trial_marker[i]));
      v[i] = trial.is_valid(f, static_cast<Eigen::Index>(tasks.trial_marker[i]));
    }
    const auto& s = ik.solve(p, v);
    ++out.frames;
    out.converged += s.converged ? 1 : 0;
    out.worst_coupling = std::max(
        out.worst_coupling, std::abs(s.q[coupling.dependent] - coupling.function.value(s.q[coupling.independent])));
    // No free coordinate moved by ±0.5° (±1 mm) lowers the cost, the coupler kept.
    for (const int c : ik.free_coordinates()) {
      const bool translation =
          mb.coordinates()[static_cast<size_t>(c)].motion_type == io::osim::MotionType::translational;
      for (const double d : {-1.0, 1.0}) {
        Eigen::VectorXd q = s.q;
        q[c] += d * (translation ? 1e-3 : 0.5 * std::numbers::pi / 180);
        if (std::isinf(constraint_weight)) mb.apply_couplings(q);
        if (ik.cost(q, p, v) < s.cost) ++out.not_minimal;
      }
    }
  }
  return out;
}

TEST(CoordinateCouplings, StrictlyEnforcedTheCoupledCoordinateFollowsExactly) {
  const k::Multibody mb(gait2392_with(kCoupler));
  ASSERT_EQ(mb.couplings().size(), 1u);
  EXPECT_TRUE(mb.is_coupled(*mb.coordinate_index("lumbar_rotation")));
  const Solved s = solve_walk(mb, std::numeric_limits<double>::infinity());
  std::printf("strict coupler: %d frames, %d converged, largest |q_dep - f(q_ind)| %.2e rad\n", s.frames, s.converged,
              s.worst_coupling);
  EXPECT_EQ(s.converged, s.frames);
  EXPECT_EQ(s.not_minimal, 0);
  EXPECT_LT(s.worst_coupling, 1e-12);
}

TEST(CoordinateCouplings, AFiniteConstraintWeightMakesTheCouplerAWeightedGoal) {
  const k::Multibody mb(gait2392_with(kCoupler));
  const Solved s = solve_walk(mb, 20);  // the setup's constraint_weight
  std::printf("coupler weighted 20: %d frames, %d converged, largest |q_dep - f(q_ind)| %.2e rad\n", s.frames,
              s.converged, s.worst_coupling);
  EXPECT_EQ(s.converged, s.frames);
  EXPECT_EQ(s.not_minimal, 0);
  EXPECT_GT(s.worst_coupling, 1e-9);  // a goal, not a constraint
  EXPECT_LT(s.worst_coupling, 0.05);
}

TEST(CoordinateCouplings, ConstraintsTheKinematicsCannotEnforceAreNamed) {
  const auto refused = [](const std::string& constraint, const char* part) {
    try {
      const k::Multibody mb(gait2392_with(constraint));
      ADD_FAILURE() << "no error for " << part;
    } catch (const k::KinematicsError& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  refused("<WeldConstraint name=\"weld\"><isEnforced>true</isEnforced></WeldConstraint>",
          "'weld' (WeldConstraint): only coordinate couplers");
  refused(
      "<CoordinateCouplerConstraint name=\"two\"><LinearFunction name=\"coupled_coordinates_function\">"
      "<coefficients>1 0</coefficients></LinearFunction><independent_coordinate_names>hip_flexion_r "
      "hip_flexion_l</independent_coordinate_names><dependent_coordinate_name>lumbar_extension"
      "</dependent_coordinate_name></CoordinateCouplerConstraint>",
      "2 independent coordinates");
  refused(
      "<CoordinateCouplerConstraint name=\"none\"><LinearFunction name=\"coupled_coordinates_function\">"
      "<coefficients>1 0</coefficients></LinearFunction><independent_coordinate_names>hip_flexion_r"
      "</independent_coordinate_names><dependent_coordinate_name>no_such</dependent_coordinate_name>"
      "</CoordinateCouplerConstraint>",
      "coordinate 'no_such' is not in the model");
  // A disabled one is not enforced, whatever its class.
  const k::Multibody mb(gait2392_with("<WeldConstraint name=\"weld\"><isEnforced>false</isEnforced></WeldConstraint>"));
  EXPECT_TRUE(mb.couplings().empty());
}

}  // namespace
