// The push-out re-solve of MuscleDeformer: the frame's energy with soft constraints pulling
// penetrating vertices to targets outside the bones, solved over their neighbourhood only.
#include "deformation_impl.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace msk::wrapping {

void MuscleDeformer::Impl::solve_local(VertexMatrix& x, const VertexMatrix& rhs, const PushOut& push) const {
  // The free region: breadth-first from the pushed vertices, attachments left fixed.
  std::vector<Eigen::Index> local(static_cast<size_t>(n()), -1);
  std::vector<Eigen::Index> free;
  std::vector<Eigen::Index> front;
  for (const Eigen::Index v : push.vertex) {
    local[static_cast<size_t>(v)] = static_cast<Eigen::Index>(free.size());
    free.push_back(v);
    front.push_back(v);
  }
  for (int ring = 0; ring < options.collision_rings && !front.empty(); ++ring) {
    std::vector<Eigen::Index> next;
    for (const Eigen::Index v : front)
      for (const Eigen::Index w : neighbours[static_cast<size_t>(v)])
        if (local[static_cast<size_t>(w)] < 0 && attachment[static_cast<size_t>(w)] < 0) {
          local[static_cast<size_t>(w)] = static_cast<Eigen::Index>(free.size());
          free.push_back(w);
          next.push_back(w);
        }
    front = std::move(next);
  }
  // Numbered in the full system's elimination order, which is a good order for this part of
  // it too: the factorisation needs no ordering of its own, which would cost more than it.
  std::sort(free.begin(), free.end(),
            [&](Eigen::Index p, Eigen::Index q) { return system->elimination_position(p) < system->elimination_position(q); });
  for (size_t r = 0; r < free.size(); ++r) local[static_cast<size_t>(free[r])] = static_cast<Eigen::Index>(r);
  // Normal equations of the free vertices: (deg + w_g + w_c) x_i − Σ_free x_j = rhs_i +
  // w_c t_i + Σ_fixed x_j (the full system's rows with the fixed neighbours moved right).
  const auto k = static_cast<Eigen::Index>(free.size());
  std::vector<Eigen::Triplet<double>> t;
  VertexMatrix b(k, 3);
  for (Eigen::Index r = 0; r < k; ++r) {
    const Eigen::Index v = free[static_cast<size_t>(r)];
    const auto& ring = neighbours[static_cast<size_t>(v)];
    double diagonal = static_cast<double>(ring.size()) + options.guidance_weight;
    b.row(r) = rhs.row(v);
    if (const int s = push.slot[static_cast<size_t>(v)]; s >= 0) {
      diagonal += options.collision_weight;
      b.row(r) += options.collision_weight * push.target[static_cast<size_t>(s)].transpose();
    }
    t.emplace_back(r, r, diagonal);
    for (const Eigen::Index w : ring) {
      if (const Eigen::Index c = local[static_cast<size_t>(w)]; c >= 0)
        t.emplace_back(r, c, -1.0);
      else
        b.row(r) += x.row(w);
    }
  }
  Eigen::SparseMatrix<double> a(k, k);
  a.setFromTriplets(t.begin(), t.end());
  VertexMatrix y;
  try {
    y = geometry::solve_spd(a, b, geometry::SparseLdlt::Ordering::as_given);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("MuscleDeformer::deform: the push-out system of " + std::to_string(k) + " vertices: " +
                             e.what());
  }
  for (Eigen::Index r = 0; r < k; ++r) x.row(free[static_cast<size_t>(r)]) = y.row(r);
}

}  // namespace msk::wrapping
