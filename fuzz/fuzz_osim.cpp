// libFuzzer target of the .osim reader: any input either parses or throws ParseError.
#include <io/osim.hpp>

#include <cstddef>
#include <cstdint>
#include <span>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const auto model = msk::io::parse_osim(std::span(reinterpret_cast<const std::byte*>(data), size), "fuzz.osim");
    (void)model.coordinate_count();
  } catch (const msk::io::ParseError&) {
  }
  return 0;
}
