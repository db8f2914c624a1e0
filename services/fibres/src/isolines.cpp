// Isolines: each crossed triangle holds one directed segment, from the edge where the corners go
// from above to below the level to the edge where they go back; a loop follows the segments
// through the shared edges.
#include <fibres/isolines.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <unordered_map>

namespace msk::fibres {
namespace {

using Index = Eigen::Index;

/// The segment a crossed triangle holds: the edge it enters by (above → below in the triangle's
/// order), the edge it leaves by (below → above), and the point on the entry edge.
struct Segment {
  Index enter_a = 0, enter_b = 0, leave_a = 0, leave_b = 0;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  EdgePoint where;
};

uint64_t edge_key(Index a, Index b) {
  return (static_cast<uint64_t>(std::min(a, b)) << 32) | static_cast<uint64_t>(std::max(a, b));
}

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

void check_inputs(const geometry::TriangleMesh& mesh, const Eigen::VectorXd& field, double value) {
  mesh.check();
  if (field.size() != mesh.vertex_count())
    throw std::invalid_argument("isolines: the field has " + std::to_string(field.size()) + " values for " +
                                std::to_string(mesh.vertex_count()) + " vertices");
  for (Index v = 0; v < field.size(); ++v)
    if (!std::isfinite(field(v)))
      throw std::invalid_argument("isolines: the field is not finite at vertex " + std::to_string(v));
  if (!std::isfinite(value)) throw std::invalid_argument("isolines: the level is not finite");
}

/// The segments of the crossed triangles.
std::vector<Segment> segments(const geometry::TriangleMesh& mesh, const Eigen::VectorXd& field, double value) {
  std::vector<Segment> out;
  for (Index f = 0; f < mesh.triangle_count(); ++f) {
    const auto t = mesh.triangles.row(f);
    if (t(0) == t(1) || t(1) == t(2) || t(2) == t(0)) continue;
    const bool up[3] = {field(t(0)) >= value, field(t(1)) >= value, field(t(2)) >= value};
    if (up[0] == up[1] && up[1] == up[2]) continue;
    Segment s;
    for (int k = 0; k < 3; ++k) {
      const Index a = t(k), b = t((k + 1) % 3);
      if (up[k] && !up[(k + 1) % 3]) {
        s.enter_a = a, s.enter_b = b;
        s.where = crossing(field, value, b, a);
        s.point = position(mesh, s.where);
      }
      if (!up[k] && up[(k + 1) % 3]) s.leave_a = a, s.leave_b = b;
    }
    out.push_back(s);
  }
  return out;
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

[[noreturn]] void unclosed(Index a, Index b, double value) {
  throw std::invalid_argument("isolines: the isoline at level " + std::to_string(value) + " does not close at edge " +
                              std::to_string(a) + "-" + std::to_string(b) +
                              " (open, non-manifold or inconsistently oriented mesh)");
}

}  // namespace

std::vector<Contour> isolines(const geometry::TriangleMesh& mesh, const Eigen::VectorXd& field, double value) {
  check_inputs(mesh, field, value);
  const auto segs = segments(mesh, field, value);
  std::unordered_map<uint64_t, size_t> entered_by;
  entered_by.reserve(segs.size());
  for (size_t i = 0; i < segs.size(); ++i)
    if (!entered_by.emplace(edge_key(segs[i].enter_a, segs[i].enter_b), i).second)
      unclosed(segs[i].enter_a, segs[i].enter_b, value);
  std::vector<char> used(segs.size(), 0);
  std::vector<Contour> out;
  for (size_t first = 0; first < segs.size(); ++first) {
    if (used[first] != 0) continue;
    std::vector<Eigen::Vector3d> points;
    std::vector<EdgePoint> edges;
    for (size_t cur = first;;) {
      used[cur] = 1;
      points.push_back(segs[cur].point);
      edges.push_back(segs[cur].where);
      const auto next = entered_by.find(edge_key(segs[cur].leave_a, segs[cur].leave_b));
      if (next == entered_by.end()) unclosed(segs[cur].leave_a, segs[cur].leave_b, value);
      if (next->second == first) break;
      if (used[next->second] != 0) unclosed(segs[cur].leave_a, segs[cur].leave_b, value);
      cur = next->second;
    }
    auto contour = finish(points, edges);
    if (contour.points.size() >= 3) out.push_back(std::move(contour));
  }
  std::stable_sort(out.begin(), out.end(), [](const Contour& a, const Contour& b) { return a.length_m > b.length_m; });
  return out;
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
