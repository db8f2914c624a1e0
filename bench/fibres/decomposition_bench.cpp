// Wall time of fibres::decompose on one muscle, with the harmonic field's share, and of a
// decomposition from a kept DecompositionBasis (the warm figure).
#include "decomposition_bench.hpp"

#include "json_line.hpp"
#include "stats.hpp"
#include "stopwatch.hpp"

#include <fibres/attachment.hpp>
#include <fibres/decomposition.hpp>
#include <fibres/decomposition_basis.hpp>
#include <fibres/harmonic_field.hpp>

#include <algorithm>
#include <memory>
#include <stdexcept>
#include <vector>

namespace bench {
namespace {

using msk::fibres::DecompositionOptions;
using msk::fibres::FibreSet;

/// The field part of decompose(), timed step by step over the same repetitions.
struct FieldTimes {
  std::vector<double> attachment_ms, factorise_ms, solve_ms;
  Eigen::Index free_vertices = 0, clamped_edges = 0;
};

/// The attachment vertices, the field solver's construction (assembly and factorisation) and
/// one solve, each timed `repetitions` times with decompose()'s own settings.
FieldTimes time_field(const msk::geometry::TriangleMesh& mesh, const msk::model::Muscle& muscle,
                      const DecompositionOptions& options, int repetitions) {
  FieldTimes t;
  for (int r = 0; r < repetitions; ++r) {
    std::vector<Eigen::Index> origin, insertion;
    t.attachment_ms.push_back(elapsed_ms([&] {
      origin = msk::fibres::attachment_vertices(mesh, muscle.origin_area, options.attachment_radius_m);
      insertion = msk::fibres::attachment_vertices(mesh, muscle.insertion_area, options.attachment_radius_m);
    }));
    std::unique_ptr<msk::fibres::HarmonicFieldSolver> solver;
    t.factorise_ms.push_back(
        elapsed_ms([&] { solver = std::make_unique<msk::fibres::HarmonicFieldSolver>(mesh, origin, insertion); }));
    t.solve_ms.push_back(elapsed_ms([&] { keep(solver->solve().sum()); }));
    t.free_vertices = solver->free_vertex_count();
    t.clamped_edges = solver->clamped_edge_count();
  }
  return t;
}

/// decompose() `repetitions` times after one untimed run; returns the times and the last set.
std::vector<double> time_decompose(const msk::geometry::TriangleMesh& mesh, const msk::model::Muscle& muscle,
                                   const DecompositionOptions& options, int repetitions, FibreSet& last) {
  last = msk::fibres::decompose(mesh, muscle.origin_area, muscle.insertion_area, options);
  std::vector<double> ms;
  for (int r = 0; r < repetitions; ++r)
    ms.push_back(
        elapsed_ms([&] { last = msk::fibres::decompose(mesh, muscle.origin_area, muscle.insertion_area, options); }));
  return ms;
}

/// The basis built `repetitions` times, then decompose(basis) `repetitions` times after one
/// untimed run: what a new model revision that left the muscle's surface and areas as they
/// were, or another N × M or template of the same muscle, costs.
struct WarmTimes {
  std::vector<double> basis_ms, decompose_ms;
};

WarmTimes time_warm(const msk::geometry::TriangleMesh& mesh, const msk::model::Muscle& muscle,
                    const DecompositionOptions& options, int repetitions) {
  WarmTimes t;
  std::unique_ptr<msk::fibres::DecompositionBasis> basis;
  for (int r = 0; r < repetitions; ++r)
    t.basis_ms.push_back(elapsed_ms([&] {
      basis = std::make_unique<msk::fibres::DecompositionBasis>(mesh, muscle.origin_area, muscle.insertion_area,
                                                                options.attachment_radius_m);
    }));
  keep(msk::fibres::decompose(*basis, options).fibres.front().length_m);
  for (int r = 0; r < repetitions; ++r)
    t.decompose_ms.push_back(elapsed_ms([&] { keep(msk::fibres::decompose(*basis, options).fibres.front().length_m); }));
  return t;
}

/// The smallest and largest of `v` (0 when empty).
double min_of(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::min_element(v.begin(), v.end()); }
double max_of(const std::vector<double>& v) { return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end()); }

}  // namespace

void run_decomposition_bench(const msk::model::PatientModel& model, const std::string& input,
                             const DecompositionCase& c) {
  const auto* muscle = model.find_muscle(c.muscle);
  if (muscle == nullptr) throw std::invalid_argument("bench: the model has no muscle " + c.muscle);
  const auto& mesh = model.find_mesh(muscle->mesh_part)->mesh;
  const DecompositionOptions options{.fibres = c.fibres, .segments = c.segments};
  const int repetitions = std::max(c.repetitions, 1);
  FibreSet set;
  const auto ms = time_decompose(mesh, *muscle, options, repetitions, set);
  const auto field = time_field(mesh, *muscle, options, repetitions);
  const double med = median(ms);
  const double field_ms = median(field.attachment_ms) + median(field.factorise_ms) + median(field.solve_ms);
  JsonLine j;
  j.add("bench", "fibres").add("metric", "decompose_ms").add("value", med).add("unit", "ms").add("stat", "median");
  j.add("input", input).add("muscle", muscle->name);
  j.add("triangles", static_cast<int64_t>(mesh.triangle_count()))
      .add("vertices", static_cast<int64_t>(mesh.vertex_count()));
  j.add("fibres", c.fibres).add("segments", c.segments).add("repetitions", repetitions);
  j.add("median_ms", med).add("min_ms", min_of(ms)).add("max_ms", max_of(ms));
  j.add("attachment_ms", median(field.attachment_ms)).add("field_factorise_ms", median(field.factorise_ms));
  j.add("field_solve_ms", median(field.solve_ms)).add("field_share", med > 0 ? field_ms / med : 0.0);
  j.add("field_free_vertices", static_cast<int64_t>(field.free_vertices));
  j.add("field_clamped_edges", static_cast<int64_t>(field.clamped_edges));
  j.add("origin_vertices", set.origin_vertices).add("insertion_vertices", set.insertion_vertices);
  j.add("multi_loop_levels", set.multi_loop_levels);
  j.add("binding_coefficients", static_cast<uint64_t>(set.binding.coefficient_count()));
  if (c.target_ms > 0) j.add("target_ms", c.target_ms).add("meets_target", med <= c.target_ms);
  j.add("note",
        "medians over the repetitions; field_share = (attachment + field_factorise + field_solve) / median, "
        "the same steps decompose() takes, timed alone");
  j.emit();
  const auto warm = time_warm(mesh, *muscle, options, repetitions);
  JsonLine w;
  w.add("bench", "fibres").add("metric", "decompose_warm_ms").add("value", median(warm.decompose_ms));
  w.add("unit", "ms").add("stat", "median").add("input", input).add("muscle", muscle->name);
  w.add("fibres", c.fibres).add("segments", c.segments).add("repetitions", repetitions);
  w.add("min_ms", min_of(warm.decompose_ms)).add("max_ms", max_of(warm.decompose_ms));
  w.add("basis_ms", median(warm.basis_ms)).add("cold_ms", med);
  w.add("note",
        "decompose(basis, options) with the DecompositionBasis (attachment vertices, harmonic field, isoline tracer, "
        "signed distance) built once beforehand: a model revision that left this muscle's surface and areas unchanged, "
        "or another N x M or template of it; basis_ms is the basis's own median build time; cold_ms is decompose_ms "
        "of the same run");
  w.emit();
}

}  // namespace bench
