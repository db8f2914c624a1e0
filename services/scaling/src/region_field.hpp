#pragma once
// The guide deformation: one regularised affine map per region fitted to that region's
// targets. It gives the Laplacian solve the local stretch each surface should take (so
// non-uniform scaling does not shear detail) and places what has no better anchor.
#include "targets.hpp"

#include <Eigen/Core>

#include <map>
#include <string>

namespace msk::scaling::detail {

struct Affine {
  Eigen::Matrix3d a = Eigen::Matrix3d::Identity();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  Eigen::Vector3d operator()(const Eigen::Vector3d& p) const { return a * p + b; }
};

/// Weighted affine fit of atlas → target pulled towards the best similarity by
/// `regularisation` (relative to the spread), so 3 or coplanar points give a similarity-like
/// map instead of a shear. Fewer than 3 points: a translation of their mean offset (or identity).
Affine fit_regularised_affine(const std::vector<const Target*>& points, double regularisation);

/// One guide affine per region; regions with fewer than 3 targets take their parent's.
std::map<std::string, Affine> region_fields(const model::PatientModel& atlas, const Targets& targets,
                                            double regularisation);

/// The field of `region`, or the identity when the model has no such region.
inline Affine field_of(const std::map<std::string, Affine>& fields, const std::string& region) {
  const auto it = fields.find(region);
  return it == fields.end() ? Affine{} : it->second;
}

/// The closest orthonormal matrix to `m` (polar decomposition), for carrying frames along.
Eigen::Matrix3d closest_rotation(const Eigen::Matrix3d& m);

}  // namespace msk::scaling::detail
