// Inverted triangles of a deformed frame and the untangling pass that smooths them out.
#include "deformation_impl.hpp"

#include <algorithm>

namespace msk::wrapping {

std::vector<Eigen::Index> MuscleDeformer::Impl::inverted(const VertexMatrix& x,
                                                         const std::vector<Eigen::Vector3d>& guided_normal) const {
  std::vector<Eigen::Index> out;
  const double* p = x.data();
  const int32_t* t = triangles.data();
  for (Eigen::Index f = 0; f < triangles.rows(); ++f) {
    // Plain arithmetic on the row-major arrays; the sign of the dot product is all that is
    // asked, so the normal is not normalised.
    const double* a = p + 3 * static_cast<Eigen::Index>(t[3 * f]);
    const double* b = p + 3 * static_cast<Eigen::Index>(t[3 * f + 1]);
    const double* c = p + 3 * static_cast<Eigen::Index>(t[3 * f + 2]);
    const double u0 = b[0] - a[0], u1 = b[1] - a[1], u2 = b[2] - a[2];
    const double v0 = c[0] - a[0], v1 = c[1] - a[1], v2 = c[2] - a[2];
    const Eigen::Vector3d& g = guided_normal[static_cast<size_t>(f)];
    const double dot = (u1 * v2 - u2 * v1) * g.x() + (u2 * v0 - u0 * v2) * g.y() + (u0 * v1 - u1 * v0) * g.z();
    if (dot < 0) out.push_back(f);
  }
  return out;
}

bool MuscleDeformer::Impl::untangle(VertexMatrix& x, const std::vector<Eigen::Vector3d>& guided_normal,
                                    const KeepOut& keep_out, std::vector<Eigen::Index> folded_now) const {
  bool moved = false;
  std::vector<char> marked(static_cast<size_t>(n()), 0);
  for (int it = 0; it < options.untangle_iterations; ++it) {
    const auto folded = it == 0 && !folded_now.empty() ? std::move(folded_now) : inverted(x, guided_normal);
    if (folded.empty()) break;
    // The free corners of every folded triangle move to the mean of their neighbours (a Jacobi
    // umbrella step), which unfolds a crease in a step or two; moving their one-rings as well
    // flattens more of the surface and, near bones, pulls pushed-out vertices back in.
    std::fill(marked.begin(), marked.end(), 0);
    std::vector<Eigen::Index> region;
    const auto mark = [&](Eigen::Index v) {
      if (attachment[static_cast<size_t>(v)] >= 0 || marked[static_cast<size_t>(v)]) return;
      marked[static_cast<size_t>(v)] = 1;
      region.push_back(v);
    };
    for (const Eigen::Index f : folded)
      for (int k = 0; k < 3; ++k) {
        mark(triangles(f, k));
      }
    if (region.empty()) break;
    VertexMatrix next = x;
    for (const Eigen::Index v : region) {
      Eigen::RowVector3d mean = Eigen::RowVector3d::Zero();
      for (const Eigen::Index w : neighbours[static_cast<size_t>(v)]) mean += x.row(w);
      next.row(v) = mean / static_cast<double>(neighbours[static_cast<size_t>(v)].size());
    }
    x = std::move(next);
    if (keep_out) keep_out(x, region);
    moved = true;
  }
  return moved;
}

}  // namespace msk::wrapping
