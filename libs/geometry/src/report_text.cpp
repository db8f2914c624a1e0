#include <geometry/validation.hpp>

#include <cstdio>

namespace msk::geometry {
namespace {

void line(std::string& out, const char* name, const std::string& value) {
  out += name;
  out += ": ";
  out += value;
  out += '\n';
}
std::string yes_no(bool b) { return b ? "yes" : "no"; }
std::string number(double x, const char* format) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, format, x);
  return buffer;
}

}  // namespace

std::string to_text(const MeshReport& r) {
  std::string out;
  line(out, "vertices", std::to_string(r.vertex_count));
  line(out, "triangles", std::to_string(r.triangle_count));
  line(out, "unreferenced vertices", std::to_string(r.unreferenced_vertex_count));
  line(out, "repeated-index triangles", std::to_string(r.repeated_index_triangle_count));
  line(out, "zero-area triangles", std::to_string(r.zero_area_triangle_count));
  line(out, "duplicate triangles", std::to_string(r.duplicate_triangle_count));
  line(out, "edges", std::to_string(r.edge_count));
  line(out, "boundary edges", std::to_string(r.boundary_edge_count));
  line(out, "non-manifold edges", std::to_string(r.non_manifold_edge_count));
  line(out, "non-manifold vertices", std::to_string(r.non_manifold_vertex_count));
  line(out, "inconsistently oriented edges", std::to_string(r.inconsistent_edge_count));
  line(out, "connected components", std::to_string(r.connected_components));
  line(out, "Euler characteristic", std::to_string(r.euler_characteristic));
  line(out, "genus", r.genus ? std::to_string(*r.genus) : "n/a (not a closed oriented 2-manifold)");
  line(out, "closed", yes_no(r.closed));
  line(out, "2-manifold", yes_no(r.two_manifold));
  line(out, "consistently oriented", yes_no(r.consistently_oriented));
  line(out, "outward oriented", yes_no(r.outward_oriented));
  line(out, "self-intersecting triangle pairs",
       r.self_intersecting_pair_count ? std::to_string(*r.self_intersecting_pair_count) : "not checked");
  line(out, "volume", number(r.volume_m3 * 1e6, "%.6f cm^3") + number(r.volume_m3, " (%.9e m^3)"));
  line(out, "area", number(r.area_m2 * 1e4, "%.6f cm^2") + number(r.area_m2, " (%.9e m^2)"));
  return out;
}

}  // namespace msk::geometry
