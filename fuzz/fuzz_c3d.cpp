// libFuzzer target of the C3D reader: any input either parses or throws ParseError; a parsed
// trial satisfies its invariants.
#include <io/c3d.hpp>

#include <cstddef>
#include <cstdint>
#include <span>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const auto r = msk::io::parse_c3d(std::span(data, size), "fuzz.c3d");
    r.trial.check();  // throws std::invalid_argument (reported as a crash) on a broken invariant
    for (const auto& [key, p] : r.parameters) (void)msk::io::describe(p);
  } catch (const msk::io::ParseError&) {
  }
  return 0;
}
