// Side partners: every side of a proper triangle goes into the bucket of its lower vertex; the
// few sides of one bucket are matched on their upper vertex.
#include "surface_topology.hpp"

#include <algorithm>
#include <cstdint>

namespace msk::fibres::detail {
namespace {

using Index = Eigen::Index;

/// A side in its lower vertex's bucket: the upper vertex, the side, and whether it runs
/// upwards (from the lower vertex to the upper one).
struct Entry {
  int32_t upper, side;
  bool up;
};

/// Pairs the sides of one bucket (all with the same lower vertex) on their upper vertex.
void pair_bucket(Entry* first, Entry* last, SurfaceTopology& t) {
  // Buckets hold about six sides: an insertion sort beats std::sort here.
  for (Entry* i = first + 1; i < last; ++i)
    for (Entry* j = i; j > first && (j - 1)->upper > j->upper; --j) std::swap(*(j - 1), *j);
  for (Entry* i = first; i < last;) {
    Entry* j = i;
    while (j < last && j->upper == i->upper) ++j;
    if (j - i == 2 && i[0].up != i[1].up) {
      t.partner[static_cast<size_t>(i[0].side)] = i[1].side;
      t.partner[static_cast<size_t>(i[1].side)] = i[0].side;
    } else {
      t.unpaired_sides += j - i;
    }
    i = j;
  }
}

}  // namespace

SurfaceTopology surface_topology(const geometry::TriangleMesh& mesh) {
  SurfaceTopology t;
  const Index triangles = mesh.triangle_count();
  t.partner.assign(static_cast<size_t>(3 * triangles), -1);
  std::vector<int32_t> start(static_cast<size_t>(mesh.vertex_count()) + 1, 0);
  for (Index f = 0; f < triangles; ++f) {
    if (!proper_triangle(mesh, f)) {
      ++t.improper_triangles;
      continue;
    }
    for (int k = 0; k < 3; ++k)
      ++start[static_cast<size_t>(std::min(mesh.triangles(f, k), mesh.triangles(f, (k + 1) % 3))) + 1];
  }
  for (size_t v = 1; v < start.size(); ++v) start[v] += start[v - 1];
  std::vector<Entry> bucketed(static_cast<size_t>(start.back()));
  std::vector<int32_t> fill(start.begin(), start.end() - 1);
  for (Index f = 0; f < triangles; ++f) {
    if (!proper_triangle(mesh, f)) continue;
    for (int k = 0; k < 3; ++k) {
      const int32_t a = mesh.triangles(f, k), b = mesh.triangles(f, (k + 1) % 3);
      bucketed[static_cast<size_t>(fill[static_cast<size_t>(std::min(a, b))]++)] = {
          std::max(a, b), static_cast<int32_t>(3 * f + k), a < b};
    }
  }
  for (size_t v = 0; v + 1 < start.size(); ++v)
    pair_bucket(bucketed.data() + start[v], bucketed.data() + start[v + 1], t);
  return t;
}

}  // namespace msk::fibres::detail
