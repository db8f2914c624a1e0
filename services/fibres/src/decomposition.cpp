// The decomposition pipeline of seed 001: areas → field → contours → template mapping →
// attachment ends → containment and smoothing. The per-surface steps are the basis's; the
// template's mean value weights do not depend on the surface and are computed beside them.
#include <fibres/decomposition.hpp>

#include <fibres/mean_value.hpp>

#include "binding_builder.hpp"
#include "decomposition_steps.hpp"
#include "parallel.hpp"
#include "row_matrix.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCore>

#include <algorithm>
#include <chrono>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

namespace msk::fibres {
namespace {

/// A contour ready for mapping: its samples as combinations of mesh vertices (K × vertices, in
/// the loop's order), their positions, the row of `samples` each position came from (the loop
/// may be reversed), the centroid and the index where mapping starts.
struct Section {
  Eigen::SparseMatrix<double, Eigen::RowMajor> samples;
  std::vector<Eigen::Vector3d> points;
  std::vector<int> rows;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  size_t start = 0;
};

Eigen::Vector3d centroid(const std::vector<Eigen::Vector3d>& p) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& x : p) c += x;
  return c / static_cast<double>(p.size());
}

/// The direction of largest spread of the points about their centroid.
Eigen::Vector3d principal_direction(const std::vector<Eigen::Vector3d>& p, const Eigen::Vector3d& c) {
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& x : p) cov += (x - c) * (x - c).transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  return eig.eigenvectors().col(2);
}

/// The loop resampled to `samples` points equally spaced by arc length from its first point,
/// each as its combination of (up to four) mesh vertices.
Eigen::SparseMatrix<double, Eigen::RowMajor> resampling(const Contour& loop, int samples, Eigen::Index vertices) {
  const size_t n = loop.points.size();
  std::vector<double> cumulative(n + 1, 0.0);
  for (size_t e = 0; e < n; ++e) cumulative[e + 1] = cumulative[e] + (loop.points[(e + 1) % n] - loop.points[e]).norm();
  detail::RowMatrixBuilder out(vertices);
  const auto add = [&](const EdgePoint& p, double weight) {
    out.add(p.below, weight * (1 - p.t));
    out.add(p.above, weight * p.t);
  };
  size_t e = 0;
  for (int j = 0; j < samples; ++j) {
    const double target = cumulative[n] * j / samples;
    while (e + 1 < n && cumulative[e + 1] <= target) ++e;
    const double span = cumulative[e + 1] - cumulative[e];
    const double f = span > 0 ? (target - cumulative[e]) / span : 0.0;
    out.next_row();
    add(loop.edges[e], 1 - f);
    add(loop.edges[(e + 1) % n], f);
  }
  return out.build();
}

std::vector<Eigen::Vector3d> positions(const Eigen::SparseMatrix<double, Eigen::RowMajor>& samples,
                                       const geometry::VertexMatrix& vertices) {
  const Eigen::Matrix<double, Eigen::Dynamic, 3> p = samples * vertices;
  std::vector<Eigen::Vector3d> out(static_cast<size_t>(p.rows()));
  for (Eigen::Index i = 0; i < p.rows(); ++i) out[static_cast<size_t>(i)] = p.row(i).transpose();
  return out;
}

/// Throws unless `samples` is a positive multiple of 4 up to max_polygon_samples.
void check_contour_samples(int samples) {
  if (samples < 4 || samples % 4 != 0 || samples > max_polygon_samples)
    throw std::invalid_argument("decompose: contour_samples = " + std::to_string(samples) +
                                " must be a positive multiple of 4 up to " + std::to_string(max_polygon_samples));
}

/// The longest isoline at every level (several loops are counted), resampled evenly.
std::vector<Section> contours(const DecompositionBasis& basis, const std::vector<double>& levels, int samples,
                              int& multi_loop) {
  const auto& mesh = basis.mesh();
  const auto all = basis.tracer().trace(basis.field(), levels);
  std::vector<Section> out;
  for (size_t l = 0; l < levels.size(); ++l) {
    const auto& loops = all[l];
    const double level = levels[l];
    if (loops.empty()) throw std::invalid_argument("decompose: no contour at field level " + std::to_string(level));
    multi_loop += loops.size() > 1;
    Section s;
    s.samples = resampling(loops.front(), samples, mesh.vertex_count());
    s.points = positions(s.samples, mesh.vertices);
    for (int j = 0; j < samples; ++j) s.rows.push_back(j);
    s.centre = centroid(s.points);
    out.push_back(std::move(s));
  }
  return out;
}

/// The section's samples in mapping order: from its start, in its (possibly reversed) order.
Eigen::SparseMatrix<double, Eigen::RowMajor> mapping_samples(const Section& s) {
  using Matrix = Eigen::SparseMatrix<double, Eigen::RowMajor>;
  const size_t k = s.rows.size();
  detail::RowMatrixBuilder out(s.samples.cols());
  for (size_t j = 0; j < k; ++j) {
    out.next_row();
    for (Matrix::InnerIterator it(s.samples, s.rows[(s.start + j) % k]); it; ++it) out.add(it.col(), it.value());
  }
  return out.build();
}

/// Gives every contour the same orientation about the muscle's axis and a start point on a
/// reference direction carried from contour to contour, so the template does not twist.
void align(std::vector<Section>& sections) {
  const size_t n = sections.size();
  const auto axis = [&](size_t i) {
    const Eigen::Vector3d d = sections[std::min(i + 1, n - 1)].centre - sections[i > 0 ? i - 1 : 0].centre;
    return d.squaredNorm() > 0 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d::UnitZ();
  };
  Eigen::Vector3d reference = principal_direction(sections.front().points, sections.front().centre);
  for (size_t i = 0; i < n; ++i) {
    auto& s = sections[i];
    const Eigen::Vector3d a = axis(i);
    Eigen::Vector3d area = Eigen::Vector3d::Zero();
    for (size_t k = 0; k < s.points.size(); ++k)
      area += (s.points[k] - s.centre).cross(s.points[(k + 1) % s.points.size()] - s.centre);
    if (area.dot(a) < 0) {
      std::reverse(s.points.begin(), s.points.end());
      std::reverse(s.rows.begin(), s.rows.end());
    }
    reference = (reference - reference.dot(a) * a).normalized();
    double best = -std::numeric_limits<double>::infinity();
    for (size_t k = 0; k < s.points.size(); ++k)
      if (const double d = (s.points[k] - s.centre).dot(reference); d > best) best = d, s.start = k;
  }
}

/// The area point nearest to x.
Eigen::Vector3d nearest(const std::vector<model::Landmark>& area, const Eigen::Vector3d& x) {
  const model::Landmark* best = &area.front();
  for (const auto& l : area)
    if ((l.position - x).squaredNorm() < (best->position - x).squaredNorm()) best = &l;
  return best->position;
}

/// The triangles around each attachment vertex (empty for the others).
using Rings = std::vector<std::vector<Eigen::Vector3i>>;
Rings attachment_rings(const geometry::TriangleMesh& mesh, const std::vector<Eigen::Index>& origin,
                       const std::vector<Eigen::Index>& insertion) {
  std::vector<char> wanted(static_cast<size_t>(mesh.vertex_count()), 0);
  for (const auto v : origin) wanted[static_cast<size_t>(v)] = 1;
  for (const auto v : insertion) wanted[static_cast<size_t>(v)] = 1;
  Rings rings(wanted.size());
  for (Eigen::Index t = 0; t < mesh.triangle_count(); ++t)
    for (int c = 0; c < 3; ++c)
      if (wanted[static_cast<size_t>(mesh.triangles(t, c))] != 0)
        rings[static_cast<size_t>(mesh.triangles(t, c))].emplace_back(mesh.triangles.row(t).transpose());
  return rings;
}

/// Binds the fibre end `end` to the attachment vertex nearest to it, in that vertex's frame.
EndBinding bind_end(const geometry::TriangleMesh& mesh, const std::vector<Eigen::Index>& area_vertices,
                    const Rings& rings, const Eigen::Vector3d& end) {
  EndBinding b;
  double best = std::numeric_limits<double>::infinity();
  for (const auto v : area_vertices)
    if (const double d = (mesh.vertices.row(v).transpose() - end).squaredNorm(); d < best) best = d, b.vertex = v;
  b.ring = rings[static_cast<size_t>(b.vertex)];
  const auto& t = b.ring.front();
  b.neighbour = t(0) == b.vertex ? t(1) : t(0);
  b.offset = vertex_frame(mesh.vertices, b).transpose() * (end - mesh.vertices.row(b.vertex).transpose());
  return b;
}

/// The fibre ends on the areas: each end contour point moved to its nearest area point (the end
/// contours hug the attachment patches; the ends go onto the areas themselves) and bound there.
void bind_ends(const geometry::TriangleMesh& mesh, const std::vector<Eigen::Index>& origin,
               const std::vector<Eigen::Index>& insertion, const std::vector<model::Landmark>& origin_area,
               const std::vector<model::Landmark>& insertion_area, const std::vector<Eigen::Vector3d>& first,
               const std::vector<Eigen::Vector3d>& last, BindingBuilder& builder) {
  const Rings rings = attachment_rings(mesh, origin, insertion);
  std::vector<EndBinding> o, i;
  for (size_t f = 0; f < first.size(); ++f) {
    o.push_back(bind_end(mesh, origin, rings, nearest(origin_area, first[f])));
    i.push_back(bind_end(mesh, insertion, rings, nearest(insertion_area, last[f])));
  }
  builder.set_ends(std::move(o), std::move(i));
}

/// Each template section's mean value weights (fibres × K, row-major) in the unit square
/// polygon of K samples. Consecutive sections with the same points (every section of a
/// parallel template) share one matrix; `of_section[i]` indexes `unique`.
struct SectionWeights {
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> unique;
  std::vector<size_t> of_section;
};

SectionWeights section_weights(const TemplateSections& sections, int samples) {
  SectionWeights out;
  std::vector<std::vector<Eigen::Vector2d>> points;
  for (int i = 0; i <= sections.segments; ++i) {
    auto p = sections.section(i);
    if (points.empty() || p != points.back()) points.push_back(std::move(p));
    out.of_section.push_back(points.size() - 1);
  }
  out.unique.resize(points.size());
  const auto polygon = unit_square_polygon(samples);
  detail::in_two_halves(static_cast<int>(points.size()), [&](int first, int last) {
    MeanValueMap map(polygon);
    for (int u = first; u < last; ++u) {
      const auto& section = points[static_cast<size_t>(u)];
      auto& w = out.unique[static_cast<size_t>(u)];
      w.resize(static_cast<Eigen::Index>(section.size()), samples);
      for (size_t f = 0; f < section.size(); ++f) map.coordinates(section[f], w.row(static_cast<Eigen::Index>(f)).data());
    }
  });
  return out;
}

/// The template of `options`, after checking the options that need no slicing (N, the shape
/// options, the smoothing passes, the contour samples).
FibreTemplate checked_template(const DecompositionOptions& options) {
  if (options.smoothing_iterations < 0) throw std::invalid_argument("decompose: smoothing_iterations is negative");
  check_contour_samples(options.contour_samples);
  return FibreTemplate(options.kind, options.fibres, options.template_options);
}

/// The template sliced into M + 1 sections (checks M) and its sections' weights.
SectionWeights template_weights(const FibreTemplate& fibre_template, const DecompositionOptions& options) {
  return section_weights(fibre_template.slice(options.segments), options.contour_samples);
}

/// Adds each section's samples and weights to the binding, and returns the fibres' first and
/// last mapped points (for binding the ends).
std::pair<std::vector<Eigen::Vector3d>, std::vector<Eigen::Vector3d>> map_sections(
    const std::vector<Section>& sections, const SectionWeights& weights, const geometry::VertexMatrix& vertices,
    BindingBuilder& builder) {
  std::vector<Eigen::Vector3d> first, last;
  for (size_t i = 0; i < sections.size(); ++i) {
    const auto& w = weights.unique[weights.of_section[i]];
    auto rows = mapping_samples(sections[i]);
    if (i == 0 || i + 1 == sections.size()) {
      const Eigen::Matrix<double, Eigen::Dynamic, 3> mapped = w * (rows * vertices);
      auto& out = i == 0 ? first : last;
      for (Eigen::Index f = 0; f < mapped.rows(); ++f) out.emplace_back(mapped.row(f).transpose());
    }
    builder.add_section(std::move(rows), w);
  }
  return {first, last};
}

/// The decomposition proper, from the basis and the template's weights.
FibreSet decompose_with(const DecompositionBasis& basis, const DecompositionOptions& options,
                        const SectionWeights& weights, std::chrono::steady_clock::time_point start) {
  const auto& muscle = basis.mesh();
  FibreSet out;
  out.segments = options.segments;
  out.origin_vertices = static_cast<int>(basis.origin_vertices().size());
  out.insertion_vertices = static_cast<int>(basis.insertion_vertices().size());
  auto sections = contours(basis, isoline_levels(options.segments), options.contour_samples, out.multi_loop_levels);
  align(sections);
  BindingBuilder builder(muscle.vertex_count(), options.fibres, options.segments);
  const auto [first, last] = map_sections(sections, weights, muscle.vertices, builder);
  bind_ends(muscle, basis.origin_vertices(), basis.insertion_vertices(), basis.origin_area(), basis.insertion_area(),
            first, last, builder);
  FibreFrame frame;
  builder.binding().evaluate(muscle.vertices, frame);
  std::vector<double> clearance;
  builder.set_anchors(detail::contain(muscle, frame, basis.distance(), clearance));
  builder.binding().evaluate(muscle.vertices, frame);
  detail::smooth(frame, options.smoothing_iterations, basis.distance(), std::move(clearance), builder);
  out.binding = builder.take();
  out.binding.evaluate(muscle.vertices, frame);  // the same arithmetic as above: the fibres are the binding's
  out.fibres.resize(static_cast<size_t>(options.fibres));
  for (int f = 0; f < options.fibres; ++f) {
    auto& fibre = out.fibres[static_cast<size_t>(f)];
    for (int k = 0; k <= options.segments; ++k) fibre.points.emplace_back(frame.point(f, k));
    fibre.length_m = frame.lengths[static_cast<size_t>(f)];
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace

FibreSet decompose(const DecompositionBasis& basis, const DecompositionOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (options.attachment_radius_m != basis.attachment_radius_m())
    throw std::invalid_argument("decompose: attachment_radius_m = " + std::to_string(options.attachment_radius_m) +
                                " differs from the basis's " + std::to_string(basis.attachment_radius_m()));
  return decompose_with(basis, options, template_weights(checked_template(options), options), start);
}

FibreSet decompose(const geometry::TriangleMesh& muscle, const std::vector<model::Landmark>& origin_area,
                   const std::vector<model::Landmark>& insertion_area, const DecompositionOptions& options,
                   std::shared_ptr<const DecompositionBasis>& kept) {
  const auto start = std::chrono::steady_clock::now();
  // The template's weights need no surface: they are computed while the basis is built.
  const FibreTemplate fibre_template = checked_template(options);
  auto weights = detail::start_beside([&] { return template_weights(fibre_template, options); });
  std::shared_ptr<const DecompositionBasis> basis;
  try {
    basis =
        std::make_shared<const DecompositionBasis>(muscle, origin_area, insertion_area, options.attachment_radius_m);
  } catch (...) {
    weights.wait();
    throw;
  }
  auto out = decompose_with(*basis, options, weights.get(), start);
  kept = std::move(basis);
  return out;
}

FibreSet decompose(const geometry::TriangleMesh& muscle, const std::vector<model::Landmark>& origin_area,
                   const std::vector<model::Landmark>& insertion_area, const DecompositionOptions& options) {
  std::shared_ptr<const DecompositionBasis> dropped;
  return decompose(muscle, origin_area, insertion_area, options, dropped);
}

}  // namespace msk::fibres
