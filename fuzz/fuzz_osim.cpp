// libFuzzer target of OpenSim's XML documents: the .osim reader and the inverse kinematics
// setup reader each either parse any input or throw ParseError.
#include <io/ik_setup.hpp>
#include <io/osim.hpp>

#include <cstddef>
#include <cstdint>
#include <span>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::span bytes(reinterpret_cast<const std::byte*>(data), size);
  try {
    const auto model = msk::io::parse_osim(bytes, "fuzz.osim");
    (void)model.coordinate_count();
  } catch (const msk::io::ParseError&) {
  }
  try {
    const auto setup = msk::io::parse_ik_setup(bytes, "fuzz_Setup_IK.xml");
    (void)setup.marker_tasks.size();
  } catch (const msk::io::ParseError&) {
  }
  return 0;
}
