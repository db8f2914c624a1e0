// libFuzzer target of the legacy VTK reader: any input either parses or throws ParseError; a
// parsed mesh satisfies its invariants (indices in range, finite coordinates, data sizes).
#include <io/vtk_legacy.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const msk::io::PolyData d =
        msk::io::parse_vtk_legacy(std::as_bytes(std::span(data, size)), "fuzz.vtk", {.length_unit_m = 0.001});
    d.mesh.check();  // throws std::invalid_argument (reported as a crash) on a broken invariant
    for (const auto& a : d.point_data)
      if (a.values.size() != static_cast<size_t>(a.components) * static_cast<size_t>(d.mesh.vertex_count()))
        std::abort();
    for (const auto& a : d.cell_data)
      if (a.values.size() != static_cast<size_t>(a.components) * static_cast<size_t>(d.mesh.triangle_count()))
        std::abort();
  } catch (const msk::io::ParseError&) {
  }
  return 0;
}
