// The decomposition pipeline of seed 001: areas → field → contours → template mapping →
// attachment ends → smoothing.
#include <fibres/decomposition.hpp>

#include <fibres/attachment.hpp>
#include <fibres/harmonic_field.hpp>
#include <fibres/isolines.hpp>
#include <fibres/mean_value.hpp>
#include <geometry/aabb_tree.hpp>

#include "binding_builder.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCore>

#include <algorithm>
#include <chrono>
#include <limits>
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
  std::vector<Eigen::Triplet<double>> triplets;
  const auto add = [&](int row, const EdgePoint& p, double weight) {
    triplets.emplace_back(row, static_cast<int>(p.below), weight * (1 - p.t));
    triplets.emplace_back(row, static_cast<int>(p.above), weight * p.t);
  };
  size_t e = 0;
  for (int j = 0; j < samples; ++j) {
    const double target = cumulative[n] * j / samples;
    while (e + 1 < n && cumulative[e + 1] <= target) ++e;
    const double span = cumulative[e + 1] - cumulative[e];
    const double f = span > 0 ? (target - cumulative[e]) / span : 0.0;
    add(j, loop.edges[e], 1 - f);
    add(j, loop.edges[(e + 1) % n], f);
  }
  Eigen::SparseMatrix<double, Eigen::RowMajor> out(samples, vertices);
  out.setFromTriplets(triplets.begin(), triplets.end());
  return out;
}

std::vector<Eigen::Vector3d> positions(const Eigen::SparseMatrix<double, Eigen::RowMajor>& samples,
                                       const geometry::VertexMatrix& vertices) {
  const Eigen::Matrix<double, Eigen::Dynamic, 3> p = samples * vertices;
  std::vector<Eigen::Vector3d> out(static_cast<size_t>(p.rows()));
  for (Eigen::Index i = 0; i < p.rows(); ++i) out[static_cast<size_t>(i)] = p.row(i).transpose();
  return out;
}

/// The longest isoline at every level (several loops are counted), resampled evenly.
std::vector<Section> contours(const geometry::TriangleMesh& mesh, const Eigen::VectorXd& field,
                              const std::vector<double>& levels, int samples, int& multi_loop) {
  if (samples < 4 || samples % 4 != 0 || samples > max_polygon_samples)
    throw std::invalid_argument("decompose: contour_samples = " + std::to_string(samples) +
                                " must be a positive multiple of 4 up to " + std::to_string(max_polygon_samples));
  std::vector<Section> out;
  for (const double level : levels) {
    const auto loops = isolines(mesh, field, level);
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
  std::vector<Eigen::Triplet<double>> triplets;
  for (size_t j = 0; j < k; ++j)
    for (Matrix::InnerIterator it(s.samples, s.rows[(s.start + j) % k]); it; ++it)
      triplets.emplace_back(static_cast<int>(j), static_cast<int>(it.col()), it.value());
  Matrix out(s.samples.rows(), s.samples.cols());
  out.setFromTriplets(triplets.begin(), triplets.end());
  return out;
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

/// The barycentric coordinates of x (in the triangle's plane) in triangle (a, b, c).
Eigen::Vector3d barycentric(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c,
                            const Eigen::Vector3d& x) {
  const Eigen::Vector3d n = (b - a).cross(c - a);
  const double area2 = n.squaredNorm();
  if (!(area2 > 0)) return Eigen::Vector3d(1, 0, 0);
  const double u = (c - b).cross(x - b).dot(n) / area2, v = (a - c).cross(x - c).dot(n) / area2;
  return {u, v, 1 - u - v};
}

/// The anchor of the point in `column`, outside the muscle with nearest surface point `closest`.
SurfaceAnchor anchor(const geometry::TriangleMesh& mesh, const geometry::AabbTree& tree, Eigen::Index column,
                     const geometry::ClosestPoint& closest) {
  SurfaceAnchor a{.column = column, .triangle = mesh.triangles.row(closest.triangle).transpose()};
  const Eigen::Vector3d p0 = mesh.vertices.row(a.triangle(0)).transpose(),
                        p1 = mesh.vertices.row(a.triangle(1)).transpose(),
                        p2 = mesh.vertices.row(a.triangle(2)).transpose();
  a.barycentric = barycentric(p0, p1, p2, closest.point);
  const Eigen::Vector3d inward = -(p1 - p0).cross(p2 - p0).normalized();
  for (const double depth : {1e-3, 5e-4, 2.5e-4, 1e-4})
    if (tree.signed_distance(closest.point + depth * inward).value < 0) {
      a.depth = depth;
      break;
    }
  return a;
}

/// Anchors every interior fibre point the mapping left outside the muscle (thin, curved
/// contours put mean value images of the square on chords that leave the section) just inside
/// the surface at its nearest point: the largest of 1, 0.5, 0.25, 0.1 mm along the inward
/// normal that is inside. `clearance` gets each point's known distance inside the muscle (0
/// for the anchored ones and the ends), for the smoothing's inside tests.
std::vector<SurfaceAnchor> contain(const geometry::TriangleMesh& mesh, const FibreFrame& frame,
                                   const geometry::AabbTree& tree, std::vector<double>& clearance) {
  struct Known {
    Eigen::Vector3d point;
    double clearance;
  };
  std::vector<SurfaceAnchor> out;
  clearance.assign(static_cast<size_t>(frame.points.cols()), 0.0);
  // Section by section, a point within a queried neighbour's clearance is inside without a
  // query (the distance is 1-Lipschitz); the neighbours are this and the previous section's.
  std::vector<Known> previous, current;
  for (int k = 1; k < frame.segments; ++k, previous = std::move(current), current.clear())
    for (int f = 0; f < frame.fibres; ++f) {
      const Eigen::Index column = static_cast<Eigen::Index>(f) * (frame.segments + 1) + k;
      const Eigen::Vector3d p = frame.points.col(column);
      double bound = 0;
      for (const auto* known : {&previous, &current})
        for (const auto& q : *known) bound = std::max(bound, q.clearance - (p - q.point).norm());
      if (bound > 0) {
        clearance[static_cast<size_t>(column)] = bound;
        continue;
      }
      const auto d = tree.signed_distance(p);
      if (d.value <= 0) {
        clearance[static_cast<size_t>(column)] = -d.value;
        current.push_back({p, -d.value});
        continue;
      }
      out.push_back(anchor(mesh, tree, column, d.closest));
    }
  return out;
}

/// (¼, ½, ¼) passes over the points between the first and last contour points (the ends lie on
/// the bones, and averaging towards them would pull the next points out of the muscle); a
/// point that smoothing would move out of the muscle stays where it was. A move shorter than
/// the point's known clearance cannot leave the muscle (the distance is 1-Lipschitz), so only
/// longer moves are queried. Each pass's choices are recorded in the binding so a deformed
/// frame replays them.
void smooth(FibreFrame& frame, int iterations, const geometry::AabbTree& muscle, std::vector<double> clearance,
            BindingBuilder& builder) {
  const int m = frame.segments;
  for (int it = 0; it < iterations; ++it) {
    std::vector<char> kept(static_cast<size_t>(frame.points.cols()), 0);
    for (int f = 0; f < frame.fibres; ++f)
      for (int k = 2; k + 2 <= m; ++k) {
        const auto column = static_cast<size_t>(f) * static_cast<size_t>(m + 1) + static_cast<size_t>(k);
        const Eigen::Vector3d q = frame.point(f, k);
        const Eigen::Vector3d p = 0.25 * frame.point(f, k - 1) + 0.5 * q + 0.25 * frame.point(f, k + 1);
        const double move = (p - q).norm();
        if (move < clearance[column]) {
          clearance[column] -= move;
          continue;
        }
        const double d = muscle.signed_distance(p).value;
        kept[column] = d > 0;
        if (d <= 0) clearance[column] = -d;
      }
    replay_smoothing(frame, kept);
    builder.add_smoothing_pass(std::move(kept));
  }
}

/// Builds each section's samples and mean value weights, and returns the fibres' first and last
/// mapped points (for binding the ends).
std::pair<std::vector<Eigen::Vector3d>, std::vector<Eigen::Vector3d>> map_sections(
    const std::vector<Section>& sections, const TemplateSections& template_sections, int samples,
    const geometry::VertexMatrix& vertices, BindingBuilder& builder) {
  const auto polygon = unit_square_polygon(samples);
  std::vector<Eigen::Vector3d> first, last;
  for (size_t i = 0; i < sections.size(); ++i) {
    const auto& points = template_sections.section(static_cast<int>(i));
    Eigen::MatrixXd weights(static_cast<Eigen::Index>(points.size()), samples);
    for (size_t f = 0; f < points.size(); ++f)
      weights.row(static_cast<Eigen::Index>(f)) = mean_value_coordinates(polygon, points[f]).transpose();
    auto rows = mapping_samples(sections[i]);
    if (i == 0 || i + 1 == sections.size()) {
      const Eigen::Matrix<double, Eigen::Dynamic, 3> mapped = weights * (rows * vertices);
      auto& out = i == 0 ? first : last;
      for (Eigen::Index f = 0; f < mapped.rows(); ++f) out.emplace_back(mapped.row(f).transpose());
    }
    builder.add_section(std::move(rows), std::move(weights));
  }
  return {first, last};
}

}  // namespace

FibreSet decompose(const geometry::TriangleMesh& muscle, const std::vector<model::Landmark>& origin_area,
                   const std::vector<model::Landmark>& insertion_area, const DecompositionOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (options.smoothing_iterations < 0) throw std::invalid_argument("decompose: smoothing_iterations is negative");
  const FibreTemplate fibre_template(options.kind, options.fibres, options.template_options);  // checks N, options
  const TemplateSections template_sections = fibre_template.slice(options.segments);           // checks M
  const auto origin = attachment_vertices(muscle, origin_area, options.attachment_radius_m);
  const auto insertion = attachment_vertices(muscle, insertion_area, options.attachment_radius_m);
  check_attachments_disjoint(origin, insertion);
  const Eigen::VectorXd field = harmonic_field(muscle, origin, insertion);

  FibreSet out;
  out.segments = options.segments;
  out.origin_vertices = static_cast<int>(origin.size());
  out.insertion_vertices = static_cast<int>(insertion.size());
  auto sections =
      contours(muscle, field, isoline_levels(options.segments), options.contour_samples, out.multi_loop_levels);
  align(sections);
  BindingBuilder builder(muscle.vertex_count(), options.fibres, options.segments);
  const auto [first, last] =
      map_sections(sections, template_sections, options.contour_samples, muscle.vertices, builder);
  bind_ends(muscle, origin, insertion, origin_area, insertion_area, first, last, builder);
  FibreFrame frame;
  builder.binding().evaluate(muscle.vertices, frame);
  const geometry::AabbTree tree(muscle);
  std::vector<double> clearance;
  builder.set_anchors(contain(muscle, frame, tree, clearance));
  builder.binding().evaluate(muscle.vertices, frame);
  smooth(frame, options.smoothing_iterations, tree, std::move(clearance), builder);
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

}  // namespace msk::fibres
