#include <fibres_node/basis_cache.hpp>

#include <iterator>
#include <utility>

namespace msk::fibres {

std::shared_ptr<const DecompositionBasis> BasisCache::find(const std::string& muscle,
                                                           const geometry::TriangleMesh& mesh,
                                                           const std::vector<model::Landmark>& origin_area,
                                                           const std::vector<model::Landmark>& insertion_area,
                                                           double attachment_radius_m) {
  std::shared_ptr<const DecompositionBasis> basis;
  {
    std::lock_guard lock(mutex_);
    const auto it = bases_.find(muscle);
    if (it == bases_.end()) return nullptr;
    basis = it->second;
  }
  // Compared outside the lock: the comparison reads the whole mesh, the basis is immutable.
  if (!basis->built_from(mesh, origin_area, insertion_area, attachment_radius_m)) return nullptr;
  std::lock_guard lock(mutex_);
  ++reuses_;
  return basis;
}

void BasisCache::store(const std::string& muscle, std::shared_ptr<const DecompositionBasis> basis) {
  std::lock_guard lock(mutex_);
  bases_[muscle] = std::move(basis);
}

void BasisCache::keep_only(const std::set<std::string>& muscles) {
  std::lock_guard lock(mutex_);
  for (auto it = bases_.begin(); it != bases_.end();)
    it = muscles.contains(it->first) ? std::next(it) : bases_.erase(it);
}

uint64_t BasisCache::reuses() const {
  std::lock_guard lock(mutex_);
  return reuses_;
}

size_t BasisCache::size() const {
  std::lock_guard lock(mutex_);
  return bases_.size();
}

}  // namespace msk::fibres
