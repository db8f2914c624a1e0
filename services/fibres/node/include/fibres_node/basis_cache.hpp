#pragma once
// Each muscle's DecompositionBasis (attachment vertices, harmonic field, isoline tracer, signed
// distance) kept across model revisions: a new revision that left a muscle's rest surface and
// attachment areas as they were, or changed only its fibre count, segments or template, costs
// that muscle only its own contours, mapping and containment instead of a new field.
#include <fibres/decomposition_basis.hpp>

#include <geometry/triangle_mesh.hpp>
#include <model/patient_model.hpp>

#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

namespace msk::fibres {

/// The kept bases, one per muscle name. Thread-safe: the muscles' workers look up and store
/// concurrently (a basis is built outside the lock, so muscles never wait for each other).
class BasisCache {
 public:
  /// The basis kept for `muscle` when it was built from exactly these inputs
  /// (DecompositionBasis::built_from), else null; counts a reuse when found.
  std::shared_ptr<const DecompositionBasis> find(const std::string& muscle, const geometry::TriangleMesh& mesh,
                                                 const std::vector<model::Landmark>& origin_area,
                                                 const std::vector<model::Landmark>& insertion_area,
                                                 double attachment_radius_m);
  /// Keeps `basis` (not null) for `muscle`, replacing the one kept before.
  void store(const std::string& muscle, std::shared_ptr<const DecompositionBasis> basis);
  /// Drops the bases of every muscle not in `muscles` (those of an earlier model or share).
  void keep_only(const std::set<std::string>& muscles);
  /// Lookups that found a basis to reuse, since construction.
  uint64_t reuses() const;
  /// Bases kept now.
  size_t size() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::string, std::shared_ptr<const DecompositionBasis>> bases_;
  uint64_t reuses_ = 0;
};

}  // namespace msk::fibres
