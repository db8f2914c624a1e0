// The per-surface part of a decomposition: the areas are projected, the signed distance and the
// isoline tracer built on a second thread while the field is solved on this one.
#include <fibres/decomposition_basis.hpp>

#include <fibres/attachment.hpp>
#include <fibres/harmonic_field.hpp>

#include "parallel.hpp"

#include <chrono>
#include <cmath>
#include <exception>
#include <future>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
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
        Parts p{.mesh = muscle,
                .origin_area = origin_area,
                .insertion_area = insertion_area,
                .radius = attachment_radius_m};
        // The mesh's half of the field (edge weights, elimination order) needs no attachment
        // vertices, and the signed distance and the isoline tracer need no field. The Laplacian,
        // the longest part, is built here while the attachment vertices are found beside it and
        // handed over as soon as they are ready; the distance and the tracer follow them there.
        using Attachments = std::pair<std::vector<Eigen::Index>, std::vector<Eigen::Index>>;
        std::promise<Attachments> attachments_promise;
        auto attachments = attachments_promise.get_future();
        auto beside = detail::start_beside([&] {
          try {
            auto origin = attachment_vertices(p.mesh, origin_area, attachment_radius_m);
            auto insertion = attachment_vertices(p.mesh, insertion_area, attachment_radius_m);
            check_attachments_disjoint(origin, insertion);
            attachments_promise.set_value({std::move(origin), std::move(insertion)});
          } catch (...) {
            attachments_promise.set_exception(std::current_exception());
          }
          return std::pair{SurfaceDistance(p.mesh), IsolineTracer(p.mesh)};
        });
        try {
          const CotangentLaplacian laplacian(p.mesh);
          // On one core the beside work was deferred: it runs here, before its attachments are read.
          if (beside.wait_for(std::chrono::seconds(0)) == std::future_status::deferred) beside.wait();
          std::tie(p.origin, p.insertion) = attachments.get();
          p.field = HarmonicFieldSolver(laplacian, p.origin, p.insertion).solve();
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
