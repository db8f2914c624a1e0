#pragma once
// All surfaces of a model stacked into one vertex array (the Laplacian's unknowns), with an
// AABB tree per surface for anchoring points to the nearest surface point.
#include <geometry/aabb_tree.hpp>
#include <model/patient_model.hpp>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace msk::scaling::detail {

/// A point bound to a surface: barycentric weights on a triangle of stacked vertices and the
/// rest offset from that surface point.
struct Anchor {
  std::array<Eigen::Index, 3> vertex{};
  Eigen::Vector3d bary = Eigen::Vector3d::Zero();
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();  ///< point - surface point, rest (m)
  Eigen::Index nearest = 0;                          ///< the triangle corner with the largest weight
  int mesh = -1;
};

class SurfaceSet {
 public:
  /// Stacks `model`'s meshes (kept by reference: the model must outlive the set).
  explicit SurfaceSet(const model::PatientModel& model);

  const model::PatientModel& model() const { return model_; }
  Eigen::Index vertex_count() const { return rest_.rows(); }
  /// First stacked row of mesh `m`.
  Eigen::Index offset(size_t m) const { return offsets_[m]; }
  const geometry::VertexMatrix& rest() const { return rest_; }
  /// The indices of the bone meshes of `region`.
  std::vector<int> bones_of(const std::string& region) const;
  /// The tree of mesh `m`, built on first use (a set used only for bones builds no muscle tree).
  const geometry::AabbTree& tree(size_t m) const;

  /// `p` bound to the nearest point of mesh `m`.
  Anchor anchor_to_mesh(int m, const Eigen::Vector3d& p) const;
  /// `p` bound to the nearest point of the nearest of `meshes`. \throws std::invalid_argument if empty.
  Anchor anchor_to_meshes(const std::vector<int>& meshes, const Eigen::Vector3d& p) const;
  /// As anchor_to_meshes by testing every triangle: for a handful of queries this is cheaper
  /// than building the trees.
  Anchor anchor_exhaustive(const std::vector<int>& meshes, const Eigen::Vector3d& p) const;
  /// Where the surface point of `a` lies in the stacked vertices `x`.
  Eigen::Vector3d surface_point(const Anchor& a, const geometry::VertexMatrix& x) const;

 private:
  const model::PatientModel& model_;
  geometry::VertexMatrix rest_;
  std::vector<Eigen::Index> offsets_;
  mutable std::vector<std::unique_ptr<geometry::AabbTree>> trees_;  // lazily built; not thread-safe
};

}  // namespace msk::scaling::detail
