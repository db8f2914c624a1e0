// The per-surface part of a decomposition: the signed distance and the isoline tracer are built
// on a second thread while the areas are projected and the field is solved on this one.
#include <fibres/decomposition_basis.hpp>

#include <fibres/attachment.hpp>
#include <fibres/harmonic_field.hpp>

#include "parallel.hpp"

#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

namespace msk::fibres {

struct DecompositionBasis::Parts {
  geometry::TriangleMesh mesh;
  std::vector<model::Landmark> origin_area, insertion_area;
  double radius = 0;
  std::vector<Eigen::Index> origin, insertion;
  Eigen::VectorXd field;
  std::optional<IsolineTracer> tracer;
  std::optional<SurfaceDistance> distance;
};

namespace {

bool same_points(const std::vector<model::Landmark>& a, const std::vector<model::Landmark>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].position != b[i].position) return false;
  return true;
}

}  // namespace

DecompositionBasis::DecompositionBasis(const geometry::TriangleMesh& muscle,
                                       const std::vector<model::Landmark>& origin_area,
                                       const std::vector<model::Landmark>& insertion_area, double attachment_radius_m)
    : DecompositionBasis([&] {
        muscle.check();
        Parts p{.mesh = muscle, .origin_area = origin_area, .insertion_area = insertion_area,
                .radius = attachment_radius_m};
        // Neither needs the field: both are built beside it, off its critical path.
        auto beside = detail::start_beside([&] { return std::pair{SurfaceDistance(p.mesh), IsolineTracer(p.mesh)}; });
        try {
          p.origin = attachment_vertices(p.mesh, origin_area, attachment_radius_m);
          p.insertion = attachment_vertices(p.mesh, insertion_area, attachment_radius_m);
          check_attachments_disjoint(p.origin, p.insertion);
          p.field = harmonic_field(p.mesh, p.origin, p.insertion);
        } catch (...) {
          beside.wait();
          throw;
        }
        auto [distance, tracer] = beside.get();
        p.distance.emplace(std::move(distance));
        p.tracer.emplace(std::move(tracer));
        return p;
      }()) {}

DecompositionBasis::DecompositionBasis(Parts&& p)
    : mesh_(std::move(p.mesh)),
      origin_area_(std::move(p.origin_area)),
      insertion_area_(std::move(p.insertion_area)),
      radius_(p.radius),
      origin_(std::move(p.origin)),
      insertion_(std::move(p.insertion)),
      field_(std::move(p.field)),
      tracer_(std::move(*p.tracer)),
      distance_(std::move(*p.distance)) {}

bool DecompositionBasis::built_from(const geometry::TriangleMesh& muscle,
                                    const std::vector<model::Landmark>& origin_area,
                                    const std::vector<model::Landmark>& insertion_area,
                                    double attachment_radius_m) const {
  return attachment_radius_m == radius_ && muscle.vertices.rows() == mesh_.vertices.rows() &&
         muscle.triangles.rows() == mesh_.triangles.rows() && muscle.vertices == mesh_.vertices &&
         muscle.triangles == mesh_.triangles && same_points(origin_area, origin_area_) &&
         same_points(insertion_area, insertion_area_);
}

}  // namespace msk::fibres
