// libFuzzer target of OpenSim's XML documents: the .osim reader and the inverse kinematics
// setup reader each either parse any input or throw ParseError; a model read is then made
// into the kinematics' multibody (its joints, functions and couplers), which either works,
// places the bodies at the default pose and applies the couplers, or throws KinematicsError.
#include <io/ik_setup.hpp>
#include <io/osim.hpp>
#include <kinematics/forward.hpp>
#include <kinematics/multibody.hpp>

#include <cstddef>
#include <cstdint>
#include <span>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::span bytes(reinterpret_cast<const std::byte*>(data), size);
  try {
    const auto model = msk::io::parse_osim(bytes, "fuzz.osim");
    (void)model.coordinate_count();
    try {
      const msk::kinematics::Multibody body(model);
      Eigen::VectorXd q = body.default_coordinates();
      body.apply_couplings(q);
      msk::kinematics::MultibodyPose pose;
      msk::kinematics::pose_at(body, q, pose);
    } catch (const msk::kinematics::KinematicsError&) {
    }
  } catch (const msk::io::ParseError&) {
  }
  try {
    const auto setup = msk::io::parse_ik_setup(bytes, "fuzz_Setup_IK.xml");
    (void)setup.marker_tasks.size();
  } catch (const msk::io::ParseError&) {
  }
  return 0;
}
