#pragma once
/// \file Nearest-point queries on a triangle mesh: a bounding volume hierarchy over the
/// triangles' centroids in Morton order (cuts where the codes' highest differing bit turns on,
/// built in O(T log T) without exact predicates), searched nearest child first. AabbTree
/// answers its closest points with it; fibres::SurfaceDistance adds its signs.
#include <geometry/closest_point.hpp>
#include <geometry/triangle_mesh.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <vector>

namespace msk::geometry {

class TriangleBvh {
 public:
  /// The nearest point of the mesh to a query.
  struct Nearest {
    Eigen::Vector3d point = Eigen::Vector3d::Zero();  ///< on the surface (m)
    Eigen::Index row = -1;                            ///< the triangle's row in the mesh
    int feature = face;                               ///< where on it (a TriangleFeature)
    double distance = 0;                              ///< Euclidean (m)
  };

  /// Builds the hierarchy over the triangles of `mesh` without a repeated index and of
  /// positive area (the others are left out). \throws std::invalid_argument when mesh.check() fails.
  explicit TriangleBvh(const TriangleMesh& mesh);

  /// No triangle was kept: nearest() may not be asked.
  bool empty() const noexcept { return stored_.empty(); }
  /// Triangles kept.
  Eigen::Index size() const noexcept { return static_cast<Eigen::Index>(stored_.size()); }

  /// The nearest point of the kept triangles to `p` (ties: the first found). The search starts
  /// from the triangle of mesh row `near_row` when it is a kept one (ties: that triangle), so
  /// a good guess prunes most boxes from the outset; any other value starts from nothing.
  /// Preconditions: !empty() and p is finite (unchecked: the callers check once).
  Nearest nearest(const Eigen::Vector3d& p, Eigen::Index near_row = -1) const;

 private:
  struct Node {
    Eigen::Vector3d lo, hi;
    int32_t first = 0, count = 0;  ///< leaf: its triangles in leaf order; inner: count 0
    int32_t left = 0;              ///< inner: the children are left and left + 1
  };
  /// A triangle in leaf order: its corners and its mesh row.
  struct Stored {
    Eigen::Vector3d a, b, c;
    int32_t row;
  };
  /// A triangle to place: the Morton code of its centroid and its mesh row.
  struct Item {
    uint32_t code;
    int32_t row;
  };
  void build(const TriangleMesh& mesh, int32_t slot, const std::vector<Item>& items, int32_t first, int32_t count);

  std::vector<Node> nodes_;
  std::vector<Stored> stored_;
  std::vector<int32_t> stored_of_row_;  ///< per mesh row: its index in stored_, or -1
};

}  // namespace msk::geometry
