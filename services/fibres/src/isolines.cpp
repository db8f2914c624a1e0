// Isolines: each crossed triangle holds one directed segment, from the side where the corners go
// from above to below the level to the side where they go back; a loop follows the segments
// from a triangle to the one across its leaving side.
#include <fibres/isolines.hpp>

#include "surface_topology.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <string>

namespace msk::fibres {
namespace {

using Index = Eigen::Index;

/// The segment a crossed triangle holds: the side it leaves by (below → above in the
/// triangle's order) and its point on the side it enters by (above → below).
struct Segment {
  int32_t triangle = 0, leave = 0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  EdgePoint where;
};

/// Where the field reaches `value` on the edge from `below` to `above` (exactly `above` when
/// its value equals the level).
EdgePoint crossing(const Eigen::VectorXd& field, double value, Index below, Index above) {
  if (field(above) == value) return {below, above, 1.0};
  return {below, above, (value - field(below)) / (field(above) - field(below))};
}

Eigen::Vector3d position(const geometry::TriangleMesh& mesh, const EdgePoint& e) {
  if (e.t == 1.0) return mesh.vertices.row(e.above).transpose();
  return mesh.vertices.row(e.below).transpose() +
         e.t * (mesh.vertices.row(e.above) - mesh.vertices.row(e.below)).transpose();
}

void check_inputs(const geometry::TriangleMesh& mesh, const Eigen::VectorXd& field,
                  const std::vector<double>& values) {
  if (field.size() != mesh.vertex_count())
    throw std::invalid_argument("isolines: the field has " + std::to_string(field.size()) + " values for " +
                                std::to_string(mesh.vertex_count()) + " vertices");
  for (Index v = 0; v < field.size(); ++v)
    if (!std::isfinite(field(v)))
      throw std::invalid_argument("isolines: the field is not finite at vertex " + std::to_string(v));
  for (const double value : values)
    if (!std::isfinite(value)) throw std::invalid_argument("isolines: the level is not finite");
}

/// The segment of triangle f, which the level crosses.
Segment segment(const geometry::TriangleMesh& mesh, const Eigen::VectorXd& field, double value, int32_t f) {
  const auto t = mesh.triangles.row(f);
  const bool up[3] = {field(t(0)) >= value, field(t(1)) >= value, field(t(2)) >= value};
  Segment s{.triangle = f};
  for (int k = 0; k < 3; ++k) {
    const Index a = t(k), b = t((k + 1) % 3);
    if (up[k] && !up[(k + 1) % 3]) {
      s.where = crossing(field, value, b, a);
      s.point = position(mesh, s.where);
    }
    if (!up[k] && up[(k + 1) % 3]) s.leave = 3 * f + k;
  }
  return s;
}

/// Drops repeated consecutive points (the loop's end included) and measures the perimeter.
Contour finish(const std::vector<Eigen::Vector3d>& points, const std::vector<EdgePoint>& edges) {
  Contour c;
  for (size_t i = 0; i < points.size(); ++i)
    if (c.points.empty() || points[i] != c.points.back()) c.points.push_back(points[i]), c.edges.push_back(edges[i]);
  while (c.points.size() > 1 && c.points.back() == c.points.front()) c.points.pop_back(), c.edges.pop_back();
  for (size_t i = 0; i < c.points.size(); ++i) c.length_m += (c.points[(i + 1) % c.points.size()] - c.points[i]).norm();
  return c;
}

[[noreturn]] void unclosed(const geometry::TriangleMesh& mesh, int32_t side, double value) {
  const Index a = mesh.triangles(side / 3, side % 3), b = mesh.triangles(side / 3, (side % 3 + 1) % 3);
  throw std::invalid_argument("isolines: the isoline at level " + std::to_string(value) + " does not close at edge " +
                              std::to_string(a) + "-" + std::to_string(b) +
                              " (open, non-manifold or inconsistently oriented mesh)");
}

/// The loops of one level through the triangles `crossed` (increasing), longest first. `slot`
/// has one entry per triangle, -1 on entry and on return.
std::vector<Contour> loops(const geometry::TriangleMesh& mesh, const std::vector<int32_t>& partner,
                           const Eigen::VectorXd& field, double value, const int32_t* crossed, size_t count,
                           std::vector<int32_t>& slot) {
  std::vector<Segment> segs(count);
  for (size_t i = 0; i < count; ++i) {
    segs[i] = segment(mesh, field, value, crossed[i]);
    slot[static_cast<size_t>(crossed[i])] = static_cast<int32_t>(i);
  }
  std::vector<char> used(count, 0);
  std::vector<Contour> out;
  std::vector<Eigen::Vector3d> points;
  std::vector<EdgePoint> edges;
  for (size_t first = 0; first < count; ++first) {
    if (used[first] != 0) continue;
    points.clear(), edges.clear();
    for (size_t cur = first;;) {
      used[cur] = 1;
      points.push_back(segs[cur].point);
      edges.push_back(segs[cur].where);
      const int32_t across = partner[static_cast<size_t>(segs[cur].leave)];
      const int32_t next = across < 0 ? -1 : slot[static_cast<size_t>(across / 3)];
      if (next < 0) unclosed(mesh, segs[cur].leave, value);
      if (static_cast<size_t>(next) == first) break;
      if (used[static_cast<size_t>(next)] != 0) unclosed(mesh, segs[cur].leave, value);
      cur = static_cast<size_t>(next);
    }
    auto contour = finish(points, edges);
    if (contour.points.size() >= 3) out.push_back(std::move(contour));
  }
  for (size_t i = 0; i < count; ++i) slot[static_cast<size_t>(crossed[i])] = -1;
  std::stable_sort(out.begin(), out.end(), [](const Contour& a, const Contour& b) { return a.length_m > b.length_m; });
  return out;
}

}  // namespace

IsolineTracer::IsolineTracer(const geometry::TriangleMesh& mesh) : mesh_(mesh) {
  mesh_.check();
  partner_ = detail::surface_topology(mesh_).partner;
}

std::vector<std::vector<Contour>> IsolineTracer::trace(const Eigen::VectorXd& field,
                                                       const std::vector<double>& values) const {
  check_inputs(mesh_, field, values);
  // Level i is crossed by triangle f when min f < value_i <= max f over its corners (a corner
  // at the level counts as above): a range of the sorted levels, so one pass buckets them all.
  std::vector<size_t> order(values.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return values[a] < values[b]; });
  std::vector<double> sorted(values.size());
  for (size_t i = 0; i < order.size(); ++i) sorted[i] = values[order[i]];
  const Index triangles = mesh_.triangle_count();
  std::vector<std::pair<uint32_t, uint32_t>> range(static_cast<size_t>(triangles), {0, 0});
  std::vector<size_t> start(sorted.size() + 1, 0);
  for (Index f = 0; f < triangles; ++f) {
    if (!detail::proper_triangle(mesh_, f)) continue;
    const auto t = mesh_.triangles.row(f);
    const double lo = std::min({field(t(0)), field(t(1)), field(t(2))});
    const double hi = std::max({field(t(0)), field(t(1)), field(t(2))});
    auto& r = range[static_cast<size_t>(f)];
    r.first = static_cast<uint32_t>(std::upper_bound(sorted.begin(), sorted.end(), lo) - sorted.begin());
    r.second = static_cast<uint32_t>(std::upper_bound(sorted.begin(), sorted.end(), hi) - sorted.begin());
    for (uint32_t l = r.first; l < r.second; ++l) ++start[l + 1];
  }
  for (size_t l = 1; l < start.size(); ++l) start[l] += start[l - 1];
  std::vector<int32_t> crossed(start.back());
  std::vector<size_t> fill(start.begin(), start.end() - 1);
  for (Index f = 0; f < triangles; ++f)
    for (uint32_t l = range[static_cast<size_t>(f)].first; l < range[static_cast<size_t>(f)].second; ++l)
      crossed[fill[l]++] = static_cast<int32_t>(f);
  std::vector<int32_t> slot(static_cast<size_t>(triangles), -1);
  std::vector<std::vector<Contour>> out(values.size());
  for (size_t l = 0; l < sorted.size(); ++l)
    out[order[l]] = loops(mesh_, partner_, field, sorted[l], crossed.data() + start[l], start[l + 1] - start[l], slot);
  return out;
}

std::vector<Contour> IsolineTracer::trace(const Eigen::VectorXd& field, double value) const {
  return std::move(trace(field, std::vector<double>{value}).front());
}

std::vector<Contour> isolines(const geometry::TriangleMesh& mesh, const Eigen::VectorXd& field, double value) {
  mesh.check();
  check_inputs(mesh, field, {value});
  return IsolineTracer(mesh).trace(field, value);
}

std::vector<double> isoline_levels(int sections) {
  if (sections < 1 || sections > 100000)
    throw std::invalid_argument("isoline_levels: the number of sections must be in [1, 100000], got " +
                                std::to_string(sections));
  std::vector<double> levels(static_cast<size_t>(sections) + 1);
  for (int k = 0; k <= sections; ++k)
    levels[static_cast<size_t>(k)] = kIsolineLevelInset + (1 - 2 * kIsolineLevelInset) * k / sections;
  return levels;
}

}  // namespace msk::fibres
