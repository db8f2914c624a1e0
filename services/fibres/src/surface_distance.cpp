// Signed distance: a median-split bounding volume hierarchy with the triangles stored in leaf
// order, a nearest-first descent, and the nearest feature's pseudo-normal for the sign.
#include <fibres/surface_distance.hpp>

#include "surface_topology.hpp"

#include <geometry/closest_point.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace msk::fibres {
namespace {

using Index = Eigen::Index;
using Vector = Eigen::Vector3d;

constexpr int kLeafSize = 4;

using geometry::face;
using geometry::nearest_on_triangle;
using geometry::side0;
using Nearest = geometry::TriangleNearest;

struct Node {
  Vector lo, hi;
  int32_t first = 0, count = 0;  ///< leaf: its triangles in leaf order; inner: count 0
  int32_t left = 0;              ///< inner: the children are left and left + 1
};

/// A triangle in leaf order: its corners and its mesh row.
struct Stored {
  Vector a, b, c;
  int32_t row;
};

double box_distance2(const Node& n, const Vector& p) {
  const Vector d = (n.lo - p).cwiseMax(p - n.hi).cwiseMax(0.0);
  return d.squaredNorm();
}

/// Whether every vertex's triangles form one fan (walking from triangle to triangle around it
/// meets all of them), given the side partners of a closed surface.
bool single_fans(const std::vector<int32_t>& partner, const std::vector<int32_t>& start,
                 const std::vector<int32_t>& corners) {
  for (size_t v = 0; v + 1 < start.size(); ++v) {
    if (start[v] == start[v + 1]) continue;
    const int32_t first = corners[static_cast<size_t>(start[v])];  // 3·f + k with corner k at v
    int32_t at = first, steps = 0;
    do {
      // The side ending at v runs from corner k + 2 to corner k; across it, v starts the side.
      at = partner[static_cast<size_t>(3 * (at / 3) + (at % 3 + 2) % 3)];
      ++steps;
    } while (at != first && steps <= start[v + 1] - start[v]);
    if (steps != start[v + 1] - start[v]) return false;
  }
  return true;
}

/// x's lowest 10 bits spread to every third bit.
uint32_t spread(uint32_t x) {
  x &= 0x3ffu;
  x = (x | (x << 16)) & 0x30000ffu;
  x = (x | (x << 8)) & 0x300f00fu;
  x = (x | (x << 4)) & 0x30c30c3u;
  x = (x | (x << 2)) & 0x9249249u;
  return x;
}

/// The rows with their centroids' 30-bit Morton codes (10 bits per axis of the centroids'
/// bounding box), sorted by code with three 10-bit radix passes.
template <class Item>
std::vector<Item> morton_items(const std::vector<Vector>& centres, const std::vector<int32_t>& rows) {
  Vector lo = Vector::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  for (const auto& c : centres) lo = lo.cwiseMin(c), hi = hi.cwiseMax(c);
  const Vector scale = (1023.0 / (hi - lo).array().max(1e-300)).matrix();
  std::vector<Item> items(rows.size()), swap(rows.size());
  for (size_t i = 0; i < rows.size(); ++i) {
    const Vector q = (centres[i] - lo).cwiseProduct(scale);
    items[i] = {spread(static_cast<uint32_t>(q.x())) | (spread(static_cast<uint32_t>(q.y())) << 1) |
                    (spread(static_cast<uint32_t>(q.z())) << 2),
                rows[i]};
  }
  for (int shift = 0; shift < 30; shift += 10) {
    std::array<size_t, 1025> count{};
    for (const auto& it : items) ++count[((it.code >> shift) & 0x3ffu) + 1];
    for (size_t d = 1; d < count.size(); ++d) count[d] += count[d - 1];
    for (const auto& it : items) swap[count[(it.code >> shift) & 0x3ffu]++] = it;
    items.swap(swap);
  }
  return items;
}

}  // namespace

struct SurfaceDistance::Impl {
  geometry::TriangleMesh mesh;
  std::vector<Node> nodes;
  std::vector<Stored> stored;
  std::vector<Vector> normal;    ///< per mesh row: unit face normal (zero for left-out rows)
  std::vector<int32_t> partner;  ///< per side: the facing side
  std::vector<int32_t> start;    ///< per vertex: its corners' range in `corners`
  std::vector<int32_t> corners;  ///< 3·f + k for the corners at each vertex
  /// Answers every query on a surface that is not a closed 2-manifold.
  std::unique_ptr<geometry::AabbTree> fallback;

  /// A triangle to place: the Morton code of its centroid and its mesh row.
  struct Item {
    uint32_t code;
    int32_t row;
  };
  /// Fills nodes[slot] with the hierarchy over items[first, first + count) (in Morton order, so
  /// a range is a region of space; boxes from the leaves up).
  void build(int32_t slot, const std::vector<Item>& items, int32_t first, int32_t count);
  Vector pseudo_normal(int32_t row, int feature) const;
};

void SurfaceDistance::Impl::build(int32_t slot, const std::vector<Item>& items, int32_t first, int32_t count) {
  if (count <= kLeafSize) {
    Vector lo = Vector::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (int32_t i = first; i < first + count; ++i)
      for (int k = 0; k < 3; ++k) {
        const Vector v = mesh.vertices.row(mesh.triangles(items[static_cast<size_t>(i)].row, k)).transpose();
        lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
      }
    nodes[static_cast<size_t>(slot)] = {.lo = lo, .hi = hi, .first = first, .count = count, .left = 0};
    return;
  }
  // Split where the highest bit in which the range's codes differ turns on (an octree-like cut
  // of space); a range of equal codes is halved.
  const uint32_t a = items[static_cast<size_t>(first)].code, b = items[static_cast<size_t>(first + count - 1)].code;
  int32_t split = count / 2;
  if (a != b) {
    const int bit = 31 - std::countl_zero(a ^ b);
    const auto begin = items.begin() + first;
    split = static_cast<int32_t>(
        std::partition_point(begin, begin + count, [&](const Item& it) { return (it.code >> bit) == (a >> bit); }) -
        begin);
  }
  // The children sit next to each other, so an inner node needs one index.
  const auto left = static_cast<int32_t>(nodes.size());
  nodes.resize(nodes.size() + 2);
  build(left, items, first, split);
  build(left + 1, items, first + split, count - split);
  const Node &l = nodes[static_cast<size_t>(left)], &r = nodes[static_cast<size_t>(left + 1)];
  nodes[static_cast<size_t>(slot)] = {
      .lo = l.lo.cwiseMin(r.lo), .hi = l.hi.cwiseMax(r.hi), .first = 0, .count = 0, .left = left};
}

Vector SurfaceDistance::Impl::pseudo_normal(int32_t row, int feature) const {
  if (feature == face) return normal[static_cast<size_t>(row)];
  if (feature >= side0) {
    const int32_t other = partner[static_cast<size_t>(3 * row + feature - side0)];
    return normal[static_cast<size_t>(row)] + normal[static_cast<size_t>(other / 3)];
  }
  // A corner: the angle-weighted normals of every triangle at the vertex.
  const auto v = static_cast<size_t>(mesh.triangles(row, feature));
  Vector n = Vector::Zero();
  for (int32_t i = start[v]; i < start[v + 1]; ++i) {
    const int32_t at = corners[static_cast<size_t>(i)], f = at / 3, k = at % 3;
    const Vector p = mesh.vertices.row(mesh.triangles(f, k)).transpose();
    const Vector u = mesh.vertices.row(mesh.triangles(f, (k + 1) % 3)).transpose() - p;
    const Vector w = mesh.vertices.row(mesh.triangles(f, (k + 2) % 3)).transpose() - p;
    n += std::atan2(u.cross(w).norm(), u.dot(w)) * normal[static_cast<size_t>(f)];
  }
  return n;
}

SurfaceDistance::SurfaceDistance(const geometry::TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  mesh.check();
  Impl& m = *impl_;
  m.mesh = mesh;
  const Index rows = mesh.triangle_count();
  m.normal.assign(static_cast<size_t>(rows), Vector::Zero());
  std::vector<Vector> centres;
  std::vector<int32_t> kept;
  double volume = 0;
  for (Index f = 0; f < rows; ++f) {
    if (!detail::proper_triangle(mesh, f)) continue;
    const Vector a = mesh.vertices.row(mesh.triangles(f, 0)).transpose(),
                 b = mesh.vertices.row(mesh.triangles(f, 1)).transpose(),
                 c = mesh.vertices.row(mesh.triangles(f, 2)).transpose();
    const Vector n = (b - a).cross(c - a);
    volume += a.dot(b.cross(c));
    if (!(n.squaredNorm() > 0)) continue;
    m.normal[static_cast<size_t>(f)] = n.normalized();
    centres.push_back((a + b + c) / 3);
    kept.push_back(static_cast<int32_t>(f));
  }
  if (kept.empty()) throw std::invalid_argument("SurfaceDistance: the mesh has no triangle of positive area");
  const auto topology = detail::surface_topology(mesh);
  m.partner = topology.partner;
  m.start.assign(static_cast<size_t>(mesh.vertex_count()) + 1, 0);
  for (Index f = 0; f < rows; ++f)
    for (int k = 0; k < 3; ++k) ++m.start[static_cast<size_t>(mesh.triangles(f, k)) + 1];
  for (size_t v = 1; v < m.start.size(); ++v) m.start[v] += m.start[v - 1];
  m.corners.resize(static_cast<size_t>(m.start.back()));
  std::vector<int32_t> fill(m.start.begin(), m.start.end() - 1);
  for (Index f = 0; f < rows; ++f)
    for (int k = 0; k < 3; ++k)
      m.corners[static_cast<size_t>(fill[static_cast<size_t>(mesh.triangles(f, k))]++)] =
          static_cast<int32_t>(3 * f + k);
  // A surface that is not a 2-manifold everywhere may also overlap itself, where the
  // pseudo-normal and the ray parity disagree (on the LHDL psoas they do): such a surface
  // keeps the parity's answers throughout.
  if (!topology.closed() || !(volume > 0) || !single_fans(m.partner, m.start, m.corners)) {
    m.fallback = std::make_unique<geometry::AabbTree>(mesh);
    return;
  }
  const auto items = morton_items<Impl::Item>(centres, kept);
  m.nodes.reserve(4 * items.size() / kLeafSize + 2);
  m.nodes.resize(1);
  m.build(0, items, 0, static_cast<int32_t>(items.size()));
  m.stored.reserve(items.size());
  for (const auto& [code, r] : items)
    m.stored.push_back({mesh.vertices.row(mesh.triangles(r, 0)).transpose(),
                        mesh.vertices.row(mesh.triangles(r, 1)).transpose(),
                        mesh.vertices.row(mesh.triangles(r, 2)).transpose(), r});
}

SurfaceDistance::~SurfaceDistance() = default;
SurfaceDistance::SurfaceDistance(SurfaceDistance&&) noexcept = default;
SurfaceDistance& SurfaceDistance::operator=(SurfaceDistance&&) noexcept = default;

bool SurfaceDistance::uses_fallback() const noexcept { return impl_->fallback != nullptr; }

geometry::SignedDistance SurfaceDistance::signed_distance(const Eigen::Vector3d& p) const {
  if (!p.allFinite()) throw std::invalid_argument("SurfaceDistance: the query point is not finite");
  const Impl& m = *impl_;
  if (m.fallback) return m.fallback->signed_distance(p);
  double best = std::numeric_limits<double>::infinity();
  Nearest nearest{Vector::Zero(), face};
  int32_t row = -1;
  // The depth is at most 30 code bits plus log2 of a run of equal codes, well below 128.
  std::array<int32_t, 128> stack;
  size_t top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = m.nodes[static_cast<size_t>(stack[--top])];
    if (box_distance2(n, p) >= best) continue;
    if (n.count > 0) {
      for (int32_t i = n.first; i < n.first + n.count; ++i) {
        const Stored& t = m.stored[static_cast<size_t>(i)];
        const Nearest q = nearest_on_triangle(p, t.a, t.b, t.c);
        if (const double d = (q.point - p).squaredNorm(); d < best) best = d, nearest = q, row = t.row;
      }
      continue;
    }
    const double dl = box_distance2(m.nodes[static_cast<size_t>(n.left)], p);
    const double dr = box_distance2(m.nodes[static_cast<size_t>(n.left + 1)], p);
    // The nearer child goes on top, so it is searched first and tightens `best` for the other.
    const int32_t near = dl <= dr ? n.left : n.left + 1, far = dl <= dr ? n.left + 1 : n.left;
    if (std::max(dl, dr) < best) stack[top++] = far;
    if (std::min(dl, dr) < best) stack[top++] = near;
  }
  geometry::SignedDistance out;
  out.closest = {.point = nearest.point, .triangle = row, .distance = std::sqrt(best)};
  if (out.closest.distance == 0) return out;
  const bool inside = (p - nearest.point).dot(m.pseudo_normal(row, nearest.feature)) < 0;
  out.value = inside ? -out.closest.distance : out.closest.distance;
  return out;
}

}  // namespace msk::fibres
