#pragma once
// The latest deformed surface of every muscle, as AABB trees its neighbours keep out of
// (muscle–muscle impenetrability). Each worker stores its own muscle's tree after a frame and
// reads its neighbours' at the start of one: a neighbour still working on the same frame is
// avoided as it was one frame earlier.
#include <geometry/aabb_tree.hpp>

#include <memory>
#include <mutex>
#include <vector>

namespace msk::wrapping {

class LatestSurfaces {
 public:
  explicit LatestSurfaces(size_t muscles) : trees_(muscles) {}

  /// Replaces muscle's surface. Precondition: muscle < the count given at construction.
  void store(size_t muscle, std::shared_ptr<const geometry::AabbTree> tree) {
    std::lock_guard lock(mutex_);
    trees_[muscle] = std::move(tree);
  }

  /// The muscle's latest surface, or null before its first frame (kept alive by the caller).
  std::shared_ptr<const geometry::AabbTree> latest(size_t muscle) const {
    std::lock_guard lock(mutex_);
    return trees_[muscle];
  }

 private:
  mutable std::mutex mutex_;
  std::vector<std::shared_ptr<const geometry::AabbTree>> trees_;
};

/// What one muscle keeps out of.
struct Impenetrability {
  bool bones = false;                        ///< its origin and insertion bones
  std::shared_ptr<LatestSurfaces> surfaces;  ///< the muscles' latest surfaces (null: none)
  std::vector<size_t> neighbours;            ///< muscles (model order) it keeps out of
};

}  // namespace msk::wrapping
