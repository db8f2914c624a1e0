#include "mesh_build.hpp"

namespace msk::io::meshio {

geometry::TriangleMesh MeshBuilder::finish(double scale) const {
  geometry::TriangleMesh mesh;
  const auto nv = static_cast<Eigen::Index>(vertex_count());
  mesh.vertices = Eigen::Map<const geometry::VertexMatrix>(xyz_.data(), nv, 3) * scale;
  mesh.triangles =
      Eigen::Map<const geometry::TriangleMatrix>(tris_.data(), static_cast<Eigen::Index>(triangle_count()), 3);
  return mesh;
}

}  // namespace msk::io::meshio
