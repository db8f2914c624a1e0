// All CGAL mesh-simplification code of the project lives in this translation unit: the
// Surface_mesh_simplification and Polygon_mesh_processing templates are expensive to compile.
#include <geometry/decimate.hpp>

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/Bounded_normal_change_filter.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_cost.h>
#include <CGAL/Surface_mesh_simplification/Policies/Edge_collapse/LindstromTurk_placement.h>
#include <CGAL/Surface_mesh_simplification/edge_collapse.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace msk::geometry {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
namespace PMP = CGAL::Polygon_mesh_processing;
namespace SMS = CGAL::Surface_mesh_simplification;

void check_options(const DecimateOptions& options) {
  if (!std::isfinite(options.triangle_ratio) || options.triangle_ratio <= 0 || options.triangle_ratio > 1)
    throw std::invalid_argument("decimate: triangle_ratio must be in (0, 1], got " +
                                std::to_string(options.triangle_ratio));
  if (options.min_triangles < 0)
    throw std::invalid_argument("decimate: min_triangles must be >= 0, got " + std::to_string(options.min_triangles));
}

/// Stops when the mesh has at most `target` faces. CGAL's own stop predicates count edges, whose
/// ratio to faces differs from 3/2 on open meshes; faces are what the caller asked for.
class FaceCountStop {
 public:
  FaceCountStop(const Mesh& mesh, Mesh::size_type target) : mesh_(&mesh), target_(target) {}
  template <typename Cost, typename Profile, typename Count>
  bool operator()(const Cost& /*cost*/, const Profile& /*profile*/, Count /*initial*/, Count /*current*/) const {
    return mesh_->number_of_faces() <= target_;
  }

 private:
  const Mesh* mesh_;
  Mesh::size_type target_;
};

/// The CGAL mesh of `mesh`: repeated-index triangles (no area, not representable) are dropped and
/// the soup is oriented consistently, duplicating non-manifold vertices.
Mesh to_surface_mesh(const TriangleMesh& mesh) {
  std::vector<Point> points;
  points.reserve(static_cast<size_t>(mesh.vertex_count()));
  for (Eigen::Index i = 0; i < mesh.vertex_count(); ++i)
    points.emplace_back(mesh.vertices(i, 0), mesh.vertices(i, 1), mesh.vertices(i, 2));
  std::vector<std::array<size_t, 3>> soup;
  soup.reserve(static_cast<size_t>(mesh.triangle_count()));
  for (Eigen::Index i = 0; i < mesh.triangle_count(); ++i) {
    const auto t = mesh.triangles.row(i);
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) continue;
    soup.push_back({static_cast<size_t>(t[0]), static_cast<size_t>(t[1]), static_cast<size_t>(t[2])});
  }
  if (soup.empty()) throw std::invalid_argument("decimate: the mesh has no triangle with three distinct vertices");
  // The return value only says whether points were duplicated, which the contract allows.
  PMP::orient_polygon_soup(points, soup);
  if (!PMP::is_polygon_soup_a_polygon_mesh(soup))
    throw std::invalid_argument(
        "decimate: CGAL cannot build a polygon mesh from the triangles even after orienting them "
        "(a duplicated oriented edge or non-manifold configuration remains); run repair() first");
  Mesh out;
  PMP::polygon_soup_to_polygon_mesh(points, soup, out);
  return out;
}

/// The triangles of `mesh` and the vertices they use (isolated vertices are left out).
TriangleMesh to_triangle_mesh(const Mesh& mesh) {
  std::vector<int32_t> index(mesh.num_vertices(), -1);
  int32_t next = 0;
  for (const Mesh::Vertex_index v : mesh.vertices())
    if (!mesh.is_isolated(v)) index[v.idx()] = next++;
  TriangleMesh out;
  out.vertices.resize(next, 3);
  for (const Mesh::Vertex_index v : mesh.vertices()) {
    if (index[v.idx()] < 0) continue;
    const Point& p = mesh.point(v);
    out.vertices.row(index[v.idx()]) << p.x(), p.y(), p.z();
  }
  out.triangles.resize(static_cast<Eigen::Index>(mesh.number_of_faces()), 3);
  Eigen::Index row = 0;
  for (const Mesh::Face_index f : mesh.faces()) {
    int corner = 0;
    for (const Mesh::Vertex_index v : mesh.vertices_around_face(mesh.halfedge(f)))
      out.triangles(row, corner++) = index[v.idx()];
    ++row;
  }
  return out;
}

}  // namespace

// Lindström–Turk cost and placement preserve volume and boundary shape to first order; the bounded
// normal change filter rejects collapses that would flip a triangle, which would otherwise fold the
// surface onto itself in thin parts (the femoral neck, the iliac wing). Edge collapse checks the
// link condition, so a closed 2-manifold stays one.
TriangleMesh decimate(const TriangleMesh& mesh, const DecimateOptions& options) {
  check_options(options);
  mesh.check();
  Mesh surface = to_surface_mesh(mesh);
  const double wanted = std::ceil(options.triangle_ratio * static_cast<double>(surface.number_of_faces()));
  const auto target = static_cast<Mesh::size_type>(std::max(wanted, static_cast<double>(options.min_triangles)));
  if (surface.number_of_faces() > target) {
    SMS::edge_collapse(surface, FaceCountStop(surface, target),
                       CGAL::parameters::get_cost(SMS::LindstromTurk_cost<Mesh>())
                           .get_placement(SMS::LindstromTurk_placement<Mesh>())
                           .filter(SMS::Bounded_normal_change_filter<>()));
  }
  return to_triangle_mesh(surface);
}

}  // namespace msk::geometry
