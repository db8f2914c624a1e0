// DistanceGrid: nodes keyed by their packed integer coordinates, filled on first use.
#include <geometry/distance_grid.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace msk::geometry {
namespace {

/// 21 bits per axis, offset so that the grid's box (and well beyond it) packs without sign.
constexpr int64_t kAxisOffset = int64_t{1} << 20;
constexpr int64_t kAxisMask = (int64_t{1} << 21) - 1;

uint64_t key(int64_t i, int64_t j, int64_t k) {
  return static_cast<uint64_t>(((i + kAxisOffset) & kAxisMask) | (((j + kAxisOffset) & kAxisMask) << 21) |
                               (((k + kAxisOffset) & kAxisMask) << 42));
}

}  // namespace

DistanceGrid::DistanceGrid(const AabbTree& tree, double spacing_m) : tree_(&tree), spacing_(spacing_m) {
  if (!tree.closed()) throw std::invalid_argument("DistanceGrid: the mesh is not a closed surface");
  if (!(spacing_m > 0) || !std::isfinite(spacing_m))
    throw std::invalid_argument("DistanceGrid: the node spacing must be positive, not " + std::to_string(spacing_m));
  origin_ = tree.bounds().isEmpty() ? Eigen::Vector3d::Zero() : Eigen::Vector3d(tree.bounds().min());
}

DistanceGrid::Node DistanceGrid::computed(const Eigen::Vector3d& node, int64_t i, int64_t j, int64_t k) const {
  // The known face neighbours bound the node's value (each lies one spacing away), which gives
  // its side wherever they are sure of it, and the nearest triangle of one of them is where
  // its own search starts.
  double lower = -std::numeric_limits<double>::infinity(), upper = std::numeric_limits<double>::infinity();
  Eigen::Index near = -1;
  const int64_t step[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  const double reach = spacing_ + slack();
  for (const auto& s : step)
    if (const auto n = value_.find(key(i + s[0], j + s[1], k + s[2])); n != value_.end()) {
      lower = std::max(lower, n->second.value - reach);
      upper = std::min(upper, n->second.value + reach);
      near = n->second.triangle;
    }
  const SignedDistance d = tree_->signed_distance(node, lower, upper, near);
  return {d.value, static_cast<int32_t>(d.closest.triangle)};
}

DistanceGrid::Bounds DistanceGrid::bounds(const Eigen::Vector3d& p) {
  const Eigen::Vector3d g = (p - origin_) / spacing_;
  const Eigen::Vector3d nearest = g.array().round();
  // Points beyond the packed range would alias other nodes: they get an exact query.
  if (!(nearest.cwiseAbs().maxCoeff() < static_cast<double>(kAxisOffset))) {
    const double d = tree_->signed_distance(p).value;
    return {d, d};
  }
  const auto i = static_cast<int64_t>(nearest.x()), j = static_cast<int64_t>(nearest.y()),
             k = static_cast<int64_t>(nearest.z());
  const Eigen::Vector3d node = origin_ + spacing_ * nearest;
  const uint64_t at = key(i, j, k);
  auto it = value_.find(at);
  if (it == value_.end()) it = value_.emplace(at, computed(node, i, j, k)).first;
  const double away = (p - node).norm() + slack();
  return {it->second.value - away, it->second.value + away};
}

}  // namespace msk::geometry
