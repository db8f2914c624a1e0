// libFuzzer target of the .nms (MSF XML) reader: any input either parses or throws ParseError.
#include <io/nms.hpp>

#include <cstddef>
#include <cstdint>
#include <span>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const auto project = msk::io::parse_nms(std::span(reinterpret_cast<const std::byte*>(data), size), "fuzz.nms");
    (void)project.surfaces();
    for (const auto* cloud : project.landmark_clouds()) (void)project.landmarks(cloud->name);
  } catch (const msk::io::ParseError&) {
  }
  return 0;
}
