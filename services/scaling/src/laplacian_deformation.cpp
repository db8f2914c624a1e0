// seed 000 §3: Laplacian scaling of all surfaces together with landmark, attachment and
// inter-surface constraints; local detail carried by the guide maps and refined rotations.
#include "constraints.hpp"
#include "deformation.hpp"
#include "laplacian_solver.hpp"
#include "surface_set.hpp"

#include <geometry/decimate.hpp>

#include <chrono>
#include <future>

namespace msk::scaling {
namespace detail {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

void report(const ScalingOptions& o, const std::string& stage, double fraction) {
  if (o.progress) o.progress(stage, fraction);
  if (o.cancelled && o.cancelled()) throw ScalingCancelled();
}

// The solve on one surface set: positions and the final local map of every vertex.
struct Solved {
  geometry::VertexMatrix x;
  std::vector<Matrix3d> local;
  int64_t constraints = 0;
};

Solved solve_surfaces(const SurfaceSet& set, const Targets& targets, const std::map<std::string, Affine>& fields,
                      const ScalingOptions& o) {
  const auto guides = vertex_guides(set, fields);
  const Eigen::Index n = set.vertex_count();
  geometry::VertexMatrix prior(n, 3);
  std::vector<Matrix3d> local(static_cast<size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    prior.row(i) = guides[static_cast<size_t>(i)](set.rest().row(i).transpose()).transpose();
    local[static_cast<size_t>(i)] = guides[static_cast<size_t>(i)].a;
  }
  std::vector<Edge> edges;
  for (size_t m = 0; m < set.model().meshes.size(); ++m) {
    auto e = mesh_edges(set.model().meshes[m].mesh, set.offset(m));
    edges.insert(edges.end(), e.begin(), e.end());
  }
  report(o, "constraints", 0.1);
  std::vector<LinearConstraint> constraints = landmark_constraints(set, targets, o.laplacian);
  append(constraints, attachment_constraints(set, o.laplacian));
  if (o.laplacian.inter_surface) append(constraints, inter_surface_constraints(set, o.laplacian));
  report(o, "factorise", 0.3);
  const int64_t constraint_count = static_cast<int64_t>(constraints.size());
  const LaplacianSolver solver(n, std::move(edges), std::move(constraints), o.laplacian.prior_weight);
  auto edge_vectors = [&](const std::vector<Matrix3d>& f) {
    std::vector<Vector3d> out(solver.edges().size());
    for (size_t e = 0; e < out.size(); ++e) {
      const auto [i, j] = solver.edges()[e];
      out[e] = 0.5 * (f[static_cast<size_t>(i)] + f[static_cast<size_t>(j)]) *
               (set.rest().row(i) - set.rest().row(j)).transpose();
    }
    return out;
  };
  report(o, "solve", 0.6);
  geometry::VertexMatrix x = solver.solve(edge_vectors(local), prior, local);
  std::vector<Matrix3d> refined = local;
  for (int it = 0; it < o.laplacian.rotation_iterations; ++it) {
    // Local step (as-rigid-as-possible): the rotation that best turns each vertex's guided
    // edges into its solved edges; global step: one more back-substitution.
    std::vector<Matrix3d> cov(static_cast<size_t>(n), Matrix3d::Zero());
    for (const auto& [i, j] : solver.edges()) {
      const Vector3d e0 = (set.rest().row(i) - set.rest().row(j)).transpose();
      const Vector3d e = (x.row(i) - x.row(j)).transpose();
      cov[static_cast<size_t>(i)] += e * (local[static_cast<size_t>(i)] * e0).transpose();
      cov[static_cast<size_t>(j)] += e * (local[static_cast<size_t>(j)] * e0).transpose();
    }
    for (Eigen::Index i = 0; i < n; ++i)
      refined[static_cast<size_t>(i)] = closest_rotation(cov[static_cast<size_t>(i)]) * local[static_cast<size_t>(i)];
    x = solver.solve(edge_vectors(refined), prior, refined);
    report(o, "refine", 0.6 + 0.3 * (it + 1) / std::max(1, o.laplacian.rotation_iterations));
  }
  return {std::move(x), std::move(refined), constraint_count};
}

// A prepared low-resolution atlas must have the atlas's parts in the same order; only its
// meshes are used (the targets and constraints come from the full atlas).
model::PatientModel checked_low_resolution(const model::PatientModel& atlas, const model::PatientModel& low) {
  if (low.meshes.size() != atlas.meshes.size())
    throw std::invalid_argument("low-resolution atlas '" + low.source + "' has " + std::to_string(low.meshes.size()) +
                                " meshes, the atlas " + std::to_string(atlas.meshes.size()));
  model::PatientModel out = atlas;
  for (size_t m = 0; m < atlas.meshes.size(); ++m) {
    if (low.meshes[m].name != atlas.meshes[m].name)
      throw std::invalid_argument("low-resolution atlas '" + low.source + "': mesh " + std::to_string(m) + " is '" +
                                  low.meshes[m].name + "', the atlas's '" + atlas.meshes[m].name + "'");
    out.meshes[m].mesh = low.meshes[m].mesh;
  }
  return out;
}

}  // namespace

}  // namespace detail

model::PatientModel decimate_atlas(const model::PatientModel& atlas, double triangle_ratio) {
  model::PatientModel low = atlas;
  low.source = atlas.source + " decimated to " + std::to_string(triangle_ratio);
  // One mesh per task: the large bones dominate, so two cores halve the time.
  std::vector<std::future<geometry::TriangleMesh>> jobs;
  for (const auto& part : atlas.meshes)
    jobs.push_back(std::async(std::launch::async, [&part, triangle_ratio] {
      return geometry::decimate(part.mesh, {.triangle_ratio = triangle_ratio});
    }));
  for (size_t m = 0; m < jobs.size(); ++m) low.meshes[m].mesh = jobs[m].get();
  return low;
}

namespace detail {

Deformation laplacian_deformation(const SurfaceSet& set, const Targets& targets,
                                  const std::map<std::string, Affine>& fields, const ScalingOptions& o) {
  report(o, "surfaces", 0.0);
  const model::PatientModel& atlas = set.model();
  const SurfaceSet* full = &set;
  auto x = std::make_shared<geometry::VertexMatrix>();
  auto local = std::make_shared<std::vector<Matrix3d>>();
  Deformation out;
  if (!o.laplacian.multi_resolution) {
    Solved s = solve_surfaces(*full, targets, fields, o);
    *x = std::move(s.x);
    *local = std::move(s.local);
    out.vertices = full->vertex_count();
    out.constraints = s.constraints;
  } else {
    report(o, "decimate", 0.0);
    const auto t0 = std::chrono::steady_clock::now();
    const model::PatientModel low_model = o.laplacian.low_resolution != nullptr
                                              ? checked_low_resolution(atlas, *o.laplacian.low_resolution)
                                              : decimate_atlas(atlas, o.laplacian.decimation_ratio);
    out.decimation_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const SurfaceSet low(low_model);
    const Solved s = solve_surfaces(low, targets, fields, o);
    // High from low: every full-resolution vertex rides on its nearest low-resolution point.
    x->resize(full->vertex_count(), 3);
    local->resize(static_cast<size_t>(full->vertex_count()));
    for (size_t m = 0; m < atlas.meshes.size(); ++m)
      for (Eigen::Index v = 0; v < atlas.meshes[m].mesh.vertex_count(); ++v) {
        const Anchor a = low.anchor_to_mesh(static_cast<int>(m), atlas.meshes[m].mesh.vertices.row(v).transpose());
        const Matrix3d& f = s.local[static_cast<size_t>(a.nearest)];
        x->row(full->offset(m) + v) = (low.surface_point(a, s.x) + f * a.offset).transpose();
        (*local)[static_cast<size_t>(full->offset(m) + v)] = f;
      }
    out.vertices = low.vertex_count();
    out.constraints = s.constraints;
  }
  for (size_t m = 0; m < atlas.meshes.size(); ++m)
    out.meshes.push_back(x->middleRows(full->offset(m), atlas.meshes[m].mesh.vertex_count()));
  // Any other point rides on the nearest bone of its region (else its region's guide).
  out.point = [full, x, local, fields](const Vector3d& p, const std::string& region) -> Vector3d {
    const auto bones = full->bones_of(region);
    if (bones.empty()) return field_of(fields, region)(p);
    const Anchor a = full->anchor_to_meshes(bones, p);
    return full->surface_point(a, *x) + (*local)[static_cast<size_t>(a.nearest)] * a.offset;
  };
  out.jacobian = [full, local, fields](const Vector3d& p, const std::string& region) -> Matrix3d {
    const auto bones = full->bones_of(region);
    if (bones.empty()) return field_of(fields, region).a;
    return (*local)[static_cast<size_t>(full->anchor_to_meshes(bones, p).nearest)];
  };
  return out;
}

}  // namespace detail
}  // namespace msk::scaling
