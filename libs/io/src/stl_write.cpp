// Binary STL writer.
#include <io/stl.hpp>

#include "mesh_bytes.hpp"
#include "mesh_text.hpp"

#include <Eigen/Geometry>

#include <bit>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace msk::io {

namespace {

void put_le(std::byte*& p, float v) {
  uint32_t u = 0;
  std::memcpy(&u, &v, 4);
  if constexpr (std::endian::native == std::endian::big) u = meshio::swap_bytes(u);
  std::memcpy(p, &u, 4);
  p += 4;
}

}  // namespace

std::vector<std::byte> encode_stl(const geometry::TriangleMesh& mesh, const StlWriteOptions& options) {
  meshio::check_length_unit(options.length_unit_m, "write_stl");
  if (options.header.size() > 80) throw std::invalid_argument("write_stl: header longer than 80 characters");
  if (options.header.size() >= 5 && meshio::iequals(std::string_view(options.header).substr(0, 5), "solid"))
    throw std::invalid_argument("write_stl: a binary STL header must not start with 'solid'");
  mesh.check();
  const auto n = static_cast<uint64_t>(mesh.triangle_count());
  if (n > std::numeric_limits<uint32_t>::max()) throw std::invalid_argument("write_stl: more than 2^32-1 triangles");
  std::vector<std::byte> out(84 + 50 * n);
  std::memcpy(out.data(), options.header.data(), options.header.size());
  auto n32 = static_cast<uint32_t>(n);
  if constexpr (std::endian::native == std::endian::big) n32 = meshio::swap_bytes(n32);
  std::memcpy(out.data() + 80, &n32, 4);
  std::byte* p = out.data() + 84;
  const double inv = 1.0 / options.length_unit_m;
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t) {
    const Eigen::Vector3d a = mesh.vertices.row(mesh.triangles(t, 0)).transpose() * inv;
    const Eigen::Vector3d b = mesh.vertices.row(mesh.triangles(t, 1)).transpose() * inv;
    const Eigen::Vector3d c = mesh.vertices.row(mesh.triangles(t, 2)).transpose() * inv;
    Eigen::Vector3d normal = (b - a).cross(c - a);
    const double len = normal.norm();
    normal = len > 0.0 ? Eigen::Vector3d(normal / len) : Eigen::Vector3d::Zero();
    for (const Eigen::Vector3d* v : {static_cast<const Eigen::Vector3d*>(&normal), &a, &b, &c})
      for (int k = 0; k < 3; ++k) put_le(p, meshio::narrow_float((*v)[k]));
    p += 2;  // attribute byte count: 0
  }
  return out;
}

void write_stl(const std::filesystem::path& path, const geometry::TriangleMesh& mesh, const StlWriteOptions& options) {
  const std::vector<std::byte> bytes = encode_stl(mesh, options);
  meshio::write_file_bytes(path, bytes);
}

}  // namespace msk::io
