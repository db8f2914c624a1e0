#pragma once
/// \file Exact signed distances of a closed mesh at the nodes of a regular grid, each computed
/// the first time a query falls near it and kept: since the signed distance is 1-Lipschitz, the
/// nearest node's value ± the way to it bounds the distance of any point, so a point that is
/// certainly outside (or inside) needs no query of its own. Made for obstacles queried frame
/// after frame in the same region (a muscle sliding over its bone), where the nodes are
/// computed once and the queries they stand in for recur. The bounds hold where the tree's
/// signed distance is continuous across space, as it is for a closed mesh whose side comes from
/// ray parity and for a 2-manifold that does not cross itself; on a 2-manifold whose sheets
/// cross, the pseudo-normal side jumps where the nearest sheet changes, and so may the bounds.
#include <geometry/aabb_tree.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <unordered_map>

namespace msk::geometry {

class DistanceGrid {
 public:
  /// A grid of node spacing `spacing_m` (m) over `tree`, which must outlive the grid.
  /// \throws std::invalid_argument when the tree is not closed() or the spacing is not positive.
  DistanceGrid(const AabbTree& tree, double spacing_m);

  /// Bounds of the signed distance at p (m; negative inside): lower ≤ tree.signed_distance(p)
  /// ≤ upper, from the nearest node (computed now if it is new). Not for concurrent use.
  /// \throws as AabbTree::signed_distance (a non-finite p).
  struct Bounds {
    double lower = 0, upper = 0;
  };
  Bounds bounds(const Eigen::Vector3d& p);

  /// Nodes computed so far.
  size_t nodes() const noexcept { return value_.size(); }

 private:
  /// A node's exact signed distance (m) and the mesh row of its nearest triangle.
  struct Node {
    double value;
    int32_t triangle;
  };
  /// Added to every Lipschitz reach: a point on a face and a node exactly a spacing from it
  /// meet the bound with equality, which rounding can tip either way.
  double slack() const noexcept { return 1e-9 * spacing_; }
  /// The node at `node`, grid coordinates (i, j, k), from the tree, helped by its known neighbours.
  Node computed(const Eigen::Vector3d& node, int64_t i, int64_t j, int64_t k) const;

  const AabbTree* tree_;
  double spacing_;
  Eigen::Vector3d origin_;
  std::unordered_map<uint64_t, Node> value_;  ///< per node key
};

}  // namespace msk::geometry
