// MuscleDeformer's exact volume restoration: cubic line searches along the system's metric
// gradient of the volume.
#include "deformation_impl.hpp"

#include <cmath>
#include <utility>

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
  // The gradient at x when it came with the volume in the same pass (no first direction); after
  // a search the volume alone tells whether it reached the tolerance, which it nearly always does.
  // With a first direction its cubic's constant term is the volume of x (the same centre and
  // sum), so the volume is not summed separately before the first search.
  VertexMatrix g;
  if (first == nullptr)
    out.volume_m3 = detail::volume_and_gradient(x, triangles, x.colwise().mean().transpose(), g);
  else if (options.volume_iterations <= 0)
    out.volume_m3 = detail::volume(x, triangles, x.colwise().mean().transpose());
  while (out.searches < options.volume_iterations && (first != nullptr || !within(out.volume_m3))) {
    VertexMatrix d;
    if (first != nullptr) {
      d = *std::exchange(first, nullptr);
    } else {
      if (g.rows() == 0) detail::volume_and_gradient(x, triangles, x.colwise().mean().transpose(), g);
      for (Eigen::Index i = 0; i < n(); ++i)
        if (held(i)) g.row(i).setZero();
      d = system->solve(g);
      g.resize(0, 3);  // x moves along d next: the gradient is of the old x
    }
    for (Eigen::Index i = 0; i < n(); ++i)
      if (held(i)) d.row(i).setZero();
    auto c = detail::volume_cubic(x, d, triangles);
    out.volume_m3 = c[0];
    if (within(c[0])) break;
    c[0] -= rest_volume;
    const double lambda = detail::cubic_root_nearest_zero(c);
    if (!std::isfinite(lambda)) break;
    x += lambda * d;
    ++out.searches;
    // V(x + λ d) is the cubic: its value at the root is the volume the vertices now enclose,
    // to rounding, as a sum over the triangles again would give it.
    out.volume_m3 = rest_volume + (c[0] + lambda * (c[1] + lambda * (c[2] + lambda * c[3])));
  }
  return out;
}

}  // namespace msk::wrapping
