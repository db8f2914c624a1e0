// Inverted triangles of a deformed frame and the untangling pass that smooths them out.
#include "deformation_impl.hpp"

#include <algorithm>

namespace msk::wrapping {

namespace {

/// Whether triangle f (corners t[3f..3f+2]) of x has turned more than 90° from its guided normal g.
/// Plain arithmetic on the row-major arrays; the sign of the dot product is all that is asked,
/// so the normal is not normalised.
bool turned(const double* p, const int32_t* t, Eigen::Index f, const Eigen::Vector3d& g) {
  const double* a = p + 3 * static_cast<Eigen::Index>(t[3 * f]);
  const double* b = p + 3 * static_cast<Eigen::Index>(t[3 * f + 1]);
  const double* c = p + 3 * static_cast<Eigen::Index>(t[3 * f + 2]);
  const double u0 = b[0] - a[0], u1 = b[1] - a[1], u2 = b[2] - a[2];
  const double v0 = c[0] - a[0], v1 = c[1] - a[1], v2 = c[2] - a[2];
  return (u1 * v2 - u2 * v1) * g.x() + (u2 * v0 - u0 * v2) * g.y() + (u0 * v1 - u1 * v0) * g.z() < 0;
}

}  // namespace

std::vector<Eigen::Index> MuscleDeformer::Impl::inverted(const VertexMatrix& x,
                                                         const std::vector<Eigen::Vector3d>& guided_normal) const {
  std::vector<Eigen::Index> out;
  for (Eigen::Index f = 0; f < triangles.rows(); ++f)
    if (turned(x.data(), triangles.data(), f, guided_normal[static_cast<size_t>(f)])) out.push_back(f);
  return out;
}

bool MuscleDeformer::Impl::untangle(VertexMatrix& x, const std::vector<Eigen::Vector3d>& guided_normal,
                                    const KeepOut& keep_out, std::vector<Eigen::Index> folded_now) const {
  bool moved = false;
  std::vector<char> marked(static_cast<size_t>(n()), 0);
  std::vector<Eigen::Index> folded = folded_now.empty() ? inverted(x, guided_normal) : std::move(folded_now);
  // Only the triangles around moved vertices can change: the others keep their flag.
  std::vector<char> is_folded(static_cast<size_t>(triangles.rows()), 0);
  for (const Eigen::Index f : folded) is_folded[static_cast<size_t>(f)] = 1;
  for (int it = 0; it < options.untangle_iterations && !folded.empty(); ++it) {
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
    VertexMatrix means(static_cast<Eigen::Index>(region.size()), 3);
    for (size_t r = 0; r < region.size(); ++r) {
      const auto& ring = neighbours[static_cast<size_t>(region[r])];
      Eigen::RowVector3d mean = Eigen::RowVector3d::Zero();
      for (const Eigen::Index w : ring) mean += x.row(w);
      means.row(static_cast<Eigen::Index>(r)) = mean / static_cast<double>(ring.size());
    }
    for (size_t r = 0; r < region.size(); ++r) x.row(region[r]) = means.row(static_cast<Eigen::Index>(r));
    if (keep_out) keep_out(x, region);
    moved = true;
    for (const Eigen::Index v : region)
      for (int32_t k = fan_start[static_cast<size_t>(v)]; k < fan_start[static_cast<size_t>(v) + 1]; ++k) {
        const int32_t f = fan[static_cast<size_t>(k)];
        is_folded[static_cast<size_t>(f)] = turned(x.data(), triangles.data(), f, guided_normal[static_cast<size_t>(f)]);
      }
    folded.clear();
    for (size_t f = 0; f < is_folded.size(); ++f)
      if (is_folded[f]) folded.push_back(static_cast<Eigen::Index>(f));
  }
  return moved;
}

}  // namespace msk::wrapping
