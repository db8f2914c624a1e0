// libFuzzer target of the PLY (ascii and binary) reader: any input either parses or throws ParseError;
// a parsed mesh satisfies its invariants (indices in range, finite coordinates).
#include <io/ply.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const msk::io::PolyData d = msk::io::parse_ply(std::as_bytes(std::span(data, size)), "fuzz.ply");
    d.mesh.check();  // throws std::invalid_argument (reported as a crash) on a broken invariant
    if (!d.point_data.empty() || !d.cell_data.empty()) std::abort();
  } catch (const msk::io::ParseError&) {
  }
  return 0;
}
