// The ARAP peer: CGAL's Surface_mesh_deformation with its default algorithm, SPOKES_AND_RIMS
// (Chao et al.'s variant of Sorkine & Alexa, whose rotation of a vertex also sees the far
// edges of its triangles), and its default solver, Eigen's SparseLU, which preprocess()
// factorises once; each deform() is then back-substitutions plus the local rotation fits.
#include "arap_peer.hpp"

#include "stats.hpp"

#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/Surface_mesh_deformation.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

namespace bench {
namespace {

using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Vertex = Mesh::Vertex_index;
using Deformation = CGAL::Surface_mesh_deformation<Mesh>;  // default tag: SPOKES_AND_RIMS
using Clock = std::chrono::steady_clock;

/// The Surface_mesh vertex of row `i` (see to_surface_mesh).
Vertex vertex(Eigen::Index i) { return Vertex(static_cast<Mesh::size_type>(i)); }

double ms_since(Clock::time_point start) {
  return std::chrono::duration<double, std::milli>(Clock::now() - start).count();
}

/// Checks the inputs before any timing so a bad sweep fails fast and cheaply.
void check_inputs(const msk::geometry::TriangleMesh& rest, const std::vector<Eigen::Index>& handles,
                  const std::vector<std::vector<Eigen::Vector3d>>& targets, int iterations) {
  if (iterations < 0) throw std::invalid_argument("arap peer: negative iteration count");
  // Without handles the Laplacian is singular, yet SparseLU factorises it without reporting
  // failure and deform() then drifts the mesh, so preprocess() cannot be relied on to catch it.
  if (handles.empty()) throw std::invalid_argument("arap peer: no handle vertices");
  for (const Eigen::Index h : handles)
    if (h < 0 || h >= rest.vertex_count())
      throw std::invalid_argument("arap peer: handle vertex " + std::to_string(h) + " out of range");
  for (size_t f = 0; f < targets.size(); ++f)
    if (targets[f].size() != handles.size())
      throw std::invalid_argument("arap peer: frame " + std::to_string(f) + " has " +
                                  std::to_string(targets[f].size()) + " targets for " + std::to_string(handles.size()) +
                                  " handles");
}

/// Copies `rest` into a Surface_mesh. Vertices are added in order, so Vertex(i) is row i of
/// rest.vertices and handle indices carry over unchanged.
Mesh to_surface_mesh(const msk::geometry::TriangleMesh& rest) {
  Mesh mesh;
  const auto faces = static_cast<Mesh::size_type>(rest.triangle_count());
  mesh.reserve(static_cast<Mesh::size_type>(rest.vertex_count()), faces * 3 / 2, faces);
  for (Eigen::Index v = 0; v < rest.vertex_count(); ++v)
    mesh.add_vertex(Point(rest.vertices(v, 0), rest.vertices(v, 1), rest.vertices(v, 2)));
  for (Eigen::Index t = 0; t < rest.triangle_count(); ++t) {
    const auto& tri = rest.triangles;
    // add_face refuses what a halfedge mesh cannot hold (non-manifold edges or vertices);
    // ARAP on a mesh missing faces would not be the same problem, so that is an error.
    if (mesh.add_face(vertex(tri(t, 0)), vertex(tri(t, 1)), vertex(tri(t, 2))) == Mesh::null_face())
      throw std::invalid_argument("arap peer: triangle " + std::to_string(t) + " is not manifold");
  }
  return mesh;
}

/// Enclosed volume (m^3) of the mesh's current points over `triangles`: the sum of the signed
/// volumes of the tetrahedra (origin, a, b, c). Reads the triangle matrix rather than the
/// Surface_mesh faces so rest and deformed volumes use exactly the same triangles.
double enclosed_volume(const Mesh& mesh, const msk::geometry::TriangleMatrix& triangles) {
  double six_v = 0;
  for (Eigen::Index t = 0; t < triangles.rows(); ++t) {
    const auto p = [&](int c) { return mesh.point(vertex(triangles(t, c))) - CGAL::ORIGIN; };
    six_v += CGAL::scalar_product(p(0), CGAL::cross_product(p(1), p(2)));
  }
  return six_v / 6.0;
}

/// Declares the whole surface the region of interest and `handles` its control vertices,
/// then factorises. Every vertex in the ROI means no implicit fixed ring: the handles alone
/// pin the solution, as our deformer's attachments do.
void prepare(Deformation& deformation, const Mesh& mesh, const std::vector<Eigen::Index>& handles) {
  deformation.insert_roi_vertices(mesh.vertices().begin(), mesh.vertices().end());
  for (const Eigen::Index h : handles) deformation.insert_control_vertex(vertex(h));
  if (!deformation.preprocess())
    throw std::runtime_error("arap peer: CGAL's preprocess() failed to factorise the Laplacian");
}

/// One frame: the handles' targets, then exactly `iterations` iterations. Tolerance 0 turns
/// off CGAL's energy-based early stop (and its per-iteration energy evaluation).
void deform_frame(Deformation& deformation, const std::vector<Eigen::Index>& handles,
                  const std::vector<Eigen::Vector3d>& targets, int iterations) {
  for (size_t k = 0; k < handles.size(); ++k)
    deformation.set_target_position(vertex(handles[k]), Point(targets[k].x(), targets[k].y(), targets[k].z()));
  deformation.deform(static_cast<unsigned int>(iterations), 0.0);
}

double mean(const std::vector<double>& values) {
  double sum = 0;
  for (const double v : values) sum += v;
  return values.empty() ? 0.0 : sum / static_cast<double>(values.size());
}

}  // namespace

ArapFigures run_arap_peer(const msk::geometry::TriangleMesh& rest, const std::vector<Eigen::Index>& handles,
                          const std::vector<std::vector<Eigen::Vector3d>>& targets, int iterations) {
  check_inputs(rest, handles, targets, iterations);
  ArapFigures figures;
  figures.frames = static_cast<int>(targets.size());
  figures.iterations = iterations;

  const auto start = Clock::now();
  Mesh mesh = to_surface_mesh(rest);
  Deformation deformation(mesh);
  prepare(deformation, mesh, handles);
  figures.preprocess_ms = ms_since(start);

  const double rest_volume = enclosed_volume(mesh, rest.triangles);
  if (!(std::abs(rest_volume) > 0)) throw std::invalid_argument("arap peer: the rest surface encloses no volume");

  // The deformation object keeps its solution and rotations between deform() calls, so each
  // frame starts from the previous frame's result without any copying on our side.
  std::vector<double> frame_ms;
  frame_ms.reserve(targets.size());
  for (const auto& frame_targets : targets) {
    const auto frame_start = Clock::now();
    deform_frame(deformation, handles, frame_targets, iterations);
    frame_ms.push_back(ms_since(frame_start));
    const double error = std::abs(enclosed_volume(mesh, rest.triangles) - rest_volume) / std::abs(rest_volume);
    figures.max_volume_error_percent = std::max(figures.max_volume_error_percent, 100.0 * error);
  }
  figures.ms_per_frame = mean(frame_ms);
  figures.median_ms_per_frame = frame_ms.empty() ? 0.0 : median(frame_ms);
  return figures;
}

}  // namespace bench
