// libFuzzer target of the VTP readers: any input either parses or throws ParseError, as
// triangles (parse_vtp) and as polylines (parse_vtp_lines); a parsed mesh or set of lines
// satisfies its invariants and survives an encode → parse round trip (raw and zlib) unchanged.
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

bool same_arrays(const std::vector<msk::io::DataArray>& a, const std::vector<msk::io::DataArray>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (!same_bits(a[i].values, b[i].values)) return false;
  return true;
}

// The polylines of the input: indices within the points, array sizes matching, and the round trip.
void check_lines(std::span<const std::byte> bytes) {
  msk::io::PolyLines d;
  try {
    d = msk::io::parse_vtp_lines(bytes, "fuzz.vtp");
  } catch (const msk::io::ParseError&) {
    return;
  }
  for (const auto& line : d.lines)
    for (const int64_t i : line)
      if (i < 0 || i >= d.points.rows()) std::abort();
  for (const auto& a : d.point_data)
    if (a.values.size() != static_cast<size_t>(a.components) * static_cast<size_t>(d.points.rows())) std::abort();
  for (const auto& a : d.cell_data)
    if (a.values.size() != static_cast<size_t>(a.components) * d.lines.size()) std::abort();
  if (!writable_names(d.point_data) || !writable_names(d.cell_data)) return;
  for (const bool compress : {false, true}) {
    const auto out = msk::io::encode_vtp_lines(d, {.compress = compress, .block_size = 256});
    const msk::io::PolyLines back = msk::io::parse_vtp_lines(out, "fuzz-roundtrip.vtp");
    if (back.points != d.points || back.lines != d.lines) std::abort();
    if (!same_arrays(back.point_data, d.point_data) || !same_arrays(back.cell_data, d.cell_data)) std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  check_lines(std::as_bytes(std::span(data, size)));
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
