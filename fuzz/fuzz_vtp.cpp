// libFuzzer target of the VTP reader: any input either parses or throws ParseError; a parsed
// mesh satisfies its invariants and survives an encode → parse round trip (raw and zlib)
// unchanged.
#include <io/vtp.hpp>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <set>
#include <span>

namespace {

void check_sizes(const msk::io::PolyData& d) {
  d.mesh.check();  // throws std::invalid_argument (reported as a crash) on a broken invariant
  for (const auto& a : d.point_data)
    if (a.values.size() != static_cast<size_t>(a.components) * static_cast<size_t>(d.mesh.vertex_count())) std::abort();
  for (const auto& a : d.cell_data)
    if (a.values.size() != static_cast<size_t>(a.components) * static_cast<size_t>(d.mesh.triangle_count()))
      std::abort();
}

bool same_bits(const std::vector<double>& a, const std::vector<double>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(double)) == 0);
}

bool writable_names(const std::vector<msk::io::DataArray>& arrays) {
  std::set<std::string> names;
  for (const auto& a : arrays)
    if (a.name.empty() || !names.insert(a.name).second) return false;
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  msk::io::PolyData d;
  try {
    d = msk::io::parse_vtp(std::as_bytes(std::span(data, size)), "fuzz.vtp");
  } catch (const msk::io::ParseError&) {
    return 0;
  }
  check_sizes(d);
  if (!writable_names(d.point_data) || !writable_names(d.cell_data)) return 0;
  for (const bool compress : {false, true}) {
    const auto bytes = msk::io::encode_vtp(d, {.compress = compress, .block_size = 256});
    const msk::io::PolyData back = msk::io::parse_vtp(bytes, "fuzz-roundtrip.vtp");
    if (back.mesh.vertices != d.mesh.vertices || back.mesh.triangles != d.mesh.triangles) std::abort();
    if (back.point_data.size() != d.point_data.size() || back.cell_data.size() != d.cell_data.size()) std::abort();
    for (size_t i = 0; i < d.point_data.size(); ++i)
      if (!same_bits(back.point_data[i].values, d.point_data[i].values)) std::abort();
    for (size_t i = 0; i < d.cell_data.size(); ++i)
      if (!same_bits(back.cell_data[i].values, d.cell_data[i].values)) std::abort();
  }
  return 0;
}
