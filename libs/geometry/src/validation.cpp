// The CGAL part of validation: exact zero-area tests and self-intersecting pairs. CGAL's
// PMP::self_intersections needs a halfedge mesh, which cannot hold the non-manifold edges real
// meshes ship with, so this works on the triangle soup with CGAL's box intersection and exact
// Epick predicates, treating shared vertices and edges as PMP does (by index).
#include <geometry/validation.hpp>

#include "mesh_topology.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Intersections_3/Segment_3_Triangle_3.h>
#include <CGAL/Intersections_3/Triangle_3_Triangle_3.h>
#include <CGAL/box_intersection_d.h>

#include <vector>

namespace msk::geometry {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Box = CGAL::Box_intersection_d::Box_with_info_d<double, 3, int32_t, CGAL::Box_intersection_d::ID_FROM_BOX_ADDRESS>;

/// Decides whether two proper, non-degenerate triangles of the soup intersect other than in
/// the vertices or the edge they share by index.
class PairTest {
 public:
  PairTest(const std::vector<Point>& points, const TriangleMatrix& triangles) : p_(points), t_(triangles) {}

  bool operator()(int32_t i, int32_t j) const {
    int shared = 0, in_i[3] = {-1, -1, -1}, in_j[3] = {-1, -1, -1};
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        if (t_(i, a) == t_(j, b)) {
          in_i[a] = b;
          in_j[b] = a;
          ++shared;
        }
    if (shared == 3) return true;  // coincident faces
    if (shared == 2) {
      const int r = in_i[0] < 0 ? 0 : in_i[1] < 0 ? 1 : 2;  // the corner of i off the shared edge
      const int s = in_j[0] < 0 ? 0 : in_j[1] < 0 ? 1 : 2;
      const Point& p = vertex(i, (r + 1) % 3);
      const Point& q = vertex(i, (r + 2) % 3);
      // Folded onto each other: coplanar with both free corners on the same side of the edge.
      return CGAL::coplanar(p, q, vertex(i, r), vertex(j, s)) &&
             CGAL::coplanar_orientation(p, q, vertex(i, r), vertex(j, s)) == CGAL::POSITIVE;
    }
    const Kernel::Triangle_3 ti(vertex(i, 0), vertex(i, 1), vertex(i, 2));
    const Kernel::Triangle_3 tj(vertex(j, 0), vertex(j, 1), vertex(j, 2));
    if (shared == 1) {
      // Only the edges opposite the shared vertex can reach into the other triangle.
      const int a = in_i[0] >= 0 ? 0 : in_i[1] >= 0 ? 1 : 2;
      const int b = in_j[0] >= 0 ? 0 : in_j[1] >= 0 ? 1 : 2;
      const Kernel::Segment_3 opposite_i(vertex(i, (a + 1) % 3), vertex(i, (a + 2) % 3));
      const Kernel::Segment_3 opposite_j(vertex(j, (b + 1) % 3), vertex(j, (b + 2) % 3));
      return CGAL::do_intersect(ti, opposite_j) || CGAL::do_intersect(tj, opposite_i);
    }
    return CGAL::do_intersect(ti, tj);
  }

 private:
  const Point& vertex(int32_t triangle, int corner) const { return p_[static_cast<size_t>(t_(triangle, corner))]; }
  const std::vector<Point>& p_;
  const TriangleMatrix& t_;
};

bool proper(const TriangleMatrix& t, Eigen::Index i) {
  return t(i, 0) != t(i, 1) && t(i, 1) != t(i, 2) && t(i, 0) != t(i, 2);
}

}  // namespace

MeshReport validate(const TriangleMesh& mesh, const ValidationOptions& options) {
  mesh.check();
  MeshReport report;
  detail::analyse_topology(mesh, report);

  std::vector<Point> points;
  points.reserve(static_cast<size_t>(mesh.vertex_count()));
  for (Eigen::Index v = 0; v < mesh.vertex_count(); ++v)
    points.emplace_back(mesh.vertices(v, 0), mesh.vertices(v, 1), mesh.vertices(v, 2));
  const TriangleMatrix& t = mesh.triangles;
  std::vector<Box> boxes;
  boxes.reserve(static_cast<size_t>(t.rows()));
  for (Eigen::Index i = 0; i < t.rows(); ++i) {
    if (!proper(t, i)) continue;
    const Point& a = points[static_cast<size_t>(t(i, 0))];
    const Point& b = points[static_cast<size_t>(t(i, 1))];
    const Point& c = points[static_cast<size_t>(t(i, 2))];
    if (CGAL::collinear(a, b, c)) {
      ++report.zero_area_triangle_count;
      continue;
    }
    boxes.emplace_back(a.bbox() + b.bbox() + c.bbox(), static_cast<int32_t>(i));
  }
  if (options.self_intersections) {
    std::vector<const Box*> handles;
    handles.reserve(boxes.size());
    for (const Box& b : boxes) handles.push_back(&b);
    const PairTest intersect(points, t);
    int64_t pairs = 0;
    CGAL::box_self_intersection_d(handles.begin(), handles.end(), [&](const Box* x, const Box* y) {
      pairs += intersect(x->info(), y->info());
    });
    report.self_intersecting_pair_count = pairs;
  }

  report.volume_m3 = enclosed_volume(mesh);
  report.area_m2 = surface_area(mesh);
  report.outward_oriented = report.closed && report.two_manifold && report.consistently_oriented && report.volume_m3 > 0;
  return report;
}

}  // namespace msk::geometry
