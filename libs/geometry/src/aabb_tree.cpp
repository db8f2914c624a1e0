#include <geometry/aabb_tree.hpp>
#include <geometry/triangle_bvh.hpp>

#include "mesh_topology.hpp"
#include "pseudo_normals.hpp"

#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/AABB_triangle_primitive.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <cmath>
#include <optional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

namespace msk::geometry {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Triangles = std::vector<Kernel::Triangle_3>;
using Primitive = CGAL::AABB_triangle_primitive<Kernel, Triangles::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;

constexpr int kMaxRayAttempts = 64;

void require_finite(const Eigen::Vector3d& p, const char* what) {
  if (!p.allFinite()) throw std::invalid_argument(std::string("AabbTree::") + what + ": query point is not finite");
}

Point to_point(const Eigen::Vector3d& p, const char* what) {
  require_finite(p, what);
  return {p.x(), p.y(), p.z()};
}

}  // namespace

struct AabbTree::Impl {
  Triangles triangles;
  Tree tree;  ///< for the ray casts of side()
  /// For the closest points: built in a fraction of the time of CGAL's distance acceleration,
  /// and queried faster.
  std::optional<TriangleBvh> bvh;
  bool closed = false;
  Point centre{0, 0, 0};
  Eigen::AlignedBox3d bounds;
  double half_diagonal = 0;
  /// For the pseudo-normal sign: the mesh and its normals (absent when not a closed,
  /// outward-oriented 2-manifold).
  TriangleMesh mesh;
  std::optional<detail::PseudoNormals> normals;
};

AabbTree::AabbTree(const TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  mesh.check();
  Impl& m = *impl_;
  const auto point = [&](Eigen::Index row, int corner) {
    const auto v = mesh.triangles(row, corner);
    return Point(mesh.vertices(v, 0), mesh.vertices(v, 1), mesh.vertices(v, 2));
  };
  for (Eigen::Index i = 0; i < mesh.triangle_count(); ++i) {
    const Point a = point(i, 0), b = point(i, 1), c = point(i, 2);
    const auto& t = mesh.triangles;
    if (t(i, 0) == t(i, 1) || t(i, 1) == t(i, 2) || t(i, 0) == t(i, 2) || CGAL::collinear(a, b, c)) continue;
    m.triangles.emplace_back(a, b, c);
  }
  if (m.triangles.empty()) return;
  m.tree.insert(m.triangles.cbegin(), m.triangles.cend());
  m.tree.build();
  m.bvh.emplace(mesh);
  // A mesh with pseudo-normals is closed and 2-manifold, so its edges are all even; only the
  // others need the parity check for the ray-casting fallback.
  m.normals = detail::pseudo_normals(mesh);
  m.closed = m.normals.has_value() || detail::every_edge_even(mesh);
  if (m.normals) m.mesh = mesh;
  const CGAL::Bbox_3 box = m.tree.bbox();
  m.bounds = Eigen::AlignedBox3d(Eigen::Vector3d(box.xmin(), box.ymin(), box.zmin()),
                                 Eigen::Vector3d(box.xmax(), box.ymax(), box.zmax()));
  m.centre = Point((box.xmin() + box.xmax()) / 2, (box.ymin() + box.ymax()) / 2, (box.zmin() + box.zmax()) / 2);
  m.half_diagonal = std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                              CGAL::square(box.zmax() - box.zmin())) /
                    2;
}

AabbTree::~AabbTree() = default;
AabbTree::AabbTree(AabbTree&&) noexcept = default;
AabbTree& AabbTree::operator=(AabbTree&&) noexcept = default;

const Eigen::AlignedBox3d& AabbTree::bounds() const noexcept { return impl_->bounds; }

Eigen::Index AabbTree::size() const noexcept { return static_cast<Eigen::Index>(impl_->triangles.size()); }

bool AabbTree::closed() const noexcept { return impl_->closed; }

ClosestPoint AabbTree::closest_point(const Eigen::Vector3d& p, Eigen::Index near_triangle) const {
  require_finite(p, "closest_point");
  if (!impl_->bvh || impl_->bvh->empty()) throw std::logic_error("AabbTree::closest_point: the tree has no triangles");
  const auto nearest = impl_->bvh->nearest(p, near_triangle);
  return {.point = nearest.point, .triangle = nearest.row, .distance = nearest.distance};
}

SignedDistance AabbTree::with_sign(const Eigen::Vector3d& p, const ClosestPoint& closest) const {
  SignedDistance out{closest, 0};
  const Impl& m = *impl_;
  if (out.closest.distance == 0) return out;
  if (!m.normals) {
    out.value = side(p) == Side::inside ? -out.closest.distance : out.closest.distance;
    return out;
  }
  const Eigen::Vector3d n = detail::pseudo_normal_at(*m.normals, m.mesh, out.closest.triangle, out.closest.point);
  out.value = (p - out.closest.point).dot(n) < 0 ? -out.closest.distance : out.closest.distance;
  return out;
}

SignedDistance AabbTree::signed_distance(const Eigen::Vector3d& p, Eigen::Index near_triangle) const {
  return with_sign(p, closest_point(p, near_triangle));
}

SignedDistance AabbTree::signed_distance(const Eigen::Vector3d& p, double lower, double upper,
                                         Eigen::Index near_triangle) const {
  const ClosestPoint closest = closest_point(p, near_triangle);
  const double d = closest.distance;
  if (d == 0) return {closest, 0};
  if (-d < lower) return {closest, d};
  if (d > upper) return {closest, -d};
  return with_sign(p, closest);
}

Side AabbTree::side(const Eigen::Vector3d& p) const {
  const Point o = to_point(p, "side");
  const Impl& m = *impl_;
  if (!m.closed)
    throw std::logic_error("AabbTree::side: the mesh is not closed (an edge has an odd number of triangles)");
  if (m.tree.do_intersect(o)) return Side::on_boundary;
  // Far enough that every point of the bounding box ahead of `o` lies between o and the end.
  const double reach = 2 * (m.half_diagonal + std::sqrt(CGAL::squared_distance(o, m.centre))) + 1;
  std::mt19937_64 random(0x6d736b);  // fixed seed: the same directions, in the same order, every call
  std::normal_distribution<double> gauss;
  std::vector<Tree::Primitive_id> hits;
  for (int attempt = 0; attempt < kMaxRayAttempts; ++attempt) {
    Kernel::Vector_3 d(gauss(random), gauss(random), gauss(random));
    const double length = std::sqrt(d.squared_length());
    if (!(length > 1e-3)) continue;
    const Point q = o + d * (reach / length);
    hits.clear();
    m.tree.all_intersected_primitives(Kernel::Segment_3(o, q), std::back_inserter(hits));
    bool degenerate = false;
    int64_t crossings = 0;
    for (const auto& id : hits) {
      const Point &a = id->vertex(0), &b = id->vertex(1), &c = id->vertex(2);
      // o is not on the triangle, so touching its plane means the segment lies in it.
      if (CGAL::orientation(a, b, c, o) == CGAL::COPLANAR || CGAL::orientation(a, b, c, q) == CGAL::COPLANAR ||
          CGAL::orientation(o, q, a, b) == CGAL::COPLANAR || CGAL::orientation(o, q, b, c) == CGAL::COPLANAR ||
          CGAL::orientation(o, q, c, a) == CGAL::COPLANAR) {
        degenerate = true;  // grazes the plane, an edge or a vertex: try another direction
        break;
      }
      ++crossings;
    }
    if (!degenerate) return crossings % 2 == 1 ? Side::inside : Side::outside;
  }
  throw std::runtime_error("AabbTree::side: every one of " + std::to_string(kMaxRayAttempts) +
                           " ray directions grazed an edge, vertex or plane");
}

}  // namespace msk::geometry
