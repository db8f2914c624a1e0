#pragma once
/// \file The triangle mesh every stage works on.
#include <Eigen/Core>

#include <cstdint>

namespace msk::geometry {

/// Vertex positions, one row per vertex, in metres.
using VertexMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
/// Triangles, one row per triangle: three vertex indices, counter-clockwise seen from outside.
using TriangleMatrix = Eigen::Matrix<int32_t, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// A triangle mesh: vertices in metres and triangles indexing them.
struct TriangleMesh {
  VertexMatrix vertices;
  TriangleMatrix triangles;

  Eigen::Index vertex_count() const noexcept { return vertices.rows(); }
  Eigen::Index triangle_count() const noexcept { return triangles.rows(); }

  /// Throws std::invalid_argument naming the first triangle whose index is out of range
  /// and the first vertex with a non-finite coordinate.
  void check() const;
};

}  // namespace msk::geometry
