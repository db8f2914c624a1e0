#include <geometry/triangle_mesh.hpp>

#include <stdexcept>
#include <string>

namespace msk::geometry {

void TriangleMesh::check() const {
  for (Eigen::Index v = 0; v < vertices.rows(); ++v)
    if (!vertices.row(v).allFinite())
      throw std::invalid_argument("vertex " + std::to_string(v) + " has a non-finite coordinate");
  const auto n = static_cast<int64_t>(vertices.rows());
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
    for (int k = 0; k < 3; ++k)
      if (triangles(t, k) < 0 || triangles(t, k) >= n)
        throw std::invalid_argument("triangle " + std::to_string(t) + " refers to vertex " +
                                    std::to_string(triangles(t, k)) + " of " + std::to_string(n));
}

}  // namespace msk::geometry
