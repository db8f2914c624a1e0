// Inverted triangles of a deformed frame and the untangling pass that smooths them out.
#include "deformation_impl.hpp"

#include <algorithm>

namespace msk::wrapping {

std::vector<Eigen::Index> MuscleDeformer::Impl::inverted(const VertexMatrix& x,
                                                         const std::vector<Eigen::Matrix3d>& rotation) const {
  std::vector<Eigen::Index> out;
  const auto normals = detail::triangle_normals(x, triangles);
  for (Eigen::Index f = 0; f < triangles.rows(); ++f) {
    const auto tri = triangles.row(f);
    const Eigen::Matrix3d r = rotation[static_cast<size_t>(tri(0))] + rotation[static_cast<size_t>(tri(1))] +
                              rotation[static_cast<size_t>(tri(2))];
    if (normals[static_cast<size_t>(f)].dot(r * rest_normals[static_cast<size_t>(f)]) < 0) out.push_back(f);
  }
  return out;
}

bool MuscleDeformer::Impl::untangle(VertexMatrix& x, const std::vector<Eigen::Matrix3d>& rotation,
                                    const KeepOut& keep_out) const {
  bool moved = false;
  std::vector<char> marked(static_cast<size_t>(n()), 0);
  for (int it = 0; it < options.untangle_iterations; ++it) {
    const auto folded = inverted(x, rotation);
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
