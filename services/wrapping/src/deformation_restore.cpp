// MuscleDeformer's exact volume restoration: cubic line searches along the system's metric
// gradient of the volume.
#include "deformation_impl.hpp"

#include <cmath>

namespace msk::wrapping {

MuscleDeformer::Impl::VolumeRestored MuscleDeformer::Impl::restore_volume(VertexMatrix& x, const PushOut* push,
                                                                         const VertexMatrix* first) const {
  const auto held = [&](Eigen::Index i) {
    return attachment[static_cast<size_t>(i)] >= 0 ||
           (push != nullptr && !push->slot.empty() && push->slot[static_cast<size_t>(i)] >= 0);
  };
  const auto within = [&](double v) {
    return std::abs(100 * (v - rest_volume) / rest_volume) <= options.volume_tolerance_percent;
  };
  VolumeRestored out;
  VertexMatrix g;
  // Without a first direction the gradient comes with the volume in one pass; after a search
  // the volume alone tells whether it reached the tolerance, which the first one nearly
  // always does.
  out.volume_m3 = first != nullptr ? detail::volume(x, triangles, x.colwise().mean().transpose())
                                   : detail::volume_and_gradient(x, triangles, x.colwise().mean().transpose(), g);
  while (out.searches < options.volume_iterations && !within(out.volume_m3)) {
    VertexMatrix d;
    if (out.searches == 0 && first != nullptr) {
      d = *first;
    } else {
      if (out.searches > 0 || first != nullptr)
        detail::volume_and_gradient(x, triangles, x.colwise().mean().transpose(), g);
      for (Eigen::Index i = 0; i < n(); ++i)
        if (held(i)) g.row(i).setZero();
      d = system->solve(g);
    }
    for (Eigen::Index i = 0; i < n(); ++i)
      if (held(i)) d.row(i).setZero();
    auto c = detail::volume_cubic(x, d, triangles);
    c[0] -= rest_volume;
    const double lambda = detail::cubic_root_nearest_zero(c);
    if (!std::isfinite(lambda)) break;
    x += lambda * d;
    ++out.searches;
    out.volume_m3 = detail::volume(x, triangles, x.colwise().mean().transpose());
  }
  return out;
}

}  // namespace msk::wrapping
