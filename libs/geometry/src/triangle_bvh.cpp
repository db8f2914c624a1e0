#include <geometry/triangle_bvh.hpp>

#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <limits>

namespace msk::geometry {
namespace {

using Vector = Eigen::Vector3d;

constexpr int kLeafSize = 4;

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

template <class Node>
double box_distance2(const Node& n, const Vector& p) {
  const Vector d = (n.lo - p).cwiseMax(p - n.hi).cwiseMax(0.0);
  return d.squaredNorm();
}

}  // namespace

TriangleBvh::TriangleBvh(const TriangleMesh& mesh) {
  mesh.check();
  std::vector<Vector> centres;
  std::vector<int32_t> kept;
  for (Eigen::Index f = 0; f < mesh.triangle_count(); ++f) {
    const auto& t = mesh.triangles;
    if (t(f, 0) == t(f, 1) || t(f, 1) == t(f, 2) || t(f, 0) == t(f, 2)) continue;
    const Vector a = mesh.vertices.row(t(f, 0)).transpose(), b = mesh.vertices.row(t(f, 1)).transpose(),
                 c = mesh.vertices.row(t(f, 2)).transpose();
    if (!((b - a).cross(c - a).squaredNorm() > 0)) continue;
    centres.push_back((a + b + c) / 3);
    kept.push_back(static_cast<int32_t>(f));
  }
  if (kept.empty()) return;
  const auto items = morton_items<Item>(centres, kept);
  nodes_.reserve(4 * items.size() / kLeafSize + 2);
  nodes_.resize(1);
  build(mesh, 0, items, 0, static_cast<int32_t>(items.size()));
  stored_.reserve(items.size());
  stored_of_row_.assign(static_cast<size_t>(mesh.triangle_count()), -1);
  for (const auto& [code, r] : items) {
    stored_of_row_[static_cast<size_t>(r)] = static_cast<int32_t>(stored_.size());
    stored_.push_back({mesh.vertices.row(mesh.triangles(r, 0)).transpose(),
                       mesh.vertices.row(mesh.triangles(r, 1)).transpose(),
                       mesh.vertices.row(mesh.triangles(r, 2)).transpose(), r});
  }
}

void TriangleBvh::build(const TriangleMesh& mesh, int32_t slot, const std::vector<Item>& items, int32_t first,
                        int32_t count) {
  if (count <= kLeafSize) {
    Vector lo = Vector::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (int32_t i = first; i < first + count; ++i)
      for (int k = 0; k < 3; ++k) {
        const Vector v = mesh.vertices.row(mesh.triangles(items[static_cast<size_t>(i)].row, k)).transpose();
        lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
      }
    nodes_[static_cast<size_t>(slot)] = {.lo = lo, .hi = hi, .first = first, .count = count, .left = 0};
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
  const auto left = static_cast<int32_t>(nodes_.size());
  nodes_.resize(nodes_.size() + 2);
  build(mesh, left, items, first, split);
  build(mesh, left + 1, items, first + split, count - split);
  const Node &l = nodes_[static_cast<size_t>(left)], &r = nodes_[static_cast<size_t>(left + 1)];
  nodes_[static_cast<size_t>(slot)] = {
      .lo = l.lo.cwiseMin(r.lo), .hi = l.hi.cwiseMax(r.hi), .first = 0, .count = 0, .left = left};
}

TriangleBvh::Nearest TriangleBvh::nearest(const Eigen::Vector3d& p, Eigen::Index near_row) const {
  double best = std::numeric_limits<double>::infinity();
  TriangleNearest found{Vector::Zero(), face};
  int32_t row = -1;
  if (near_row >= 0 && near_row < static_cast<Eigen::Index>(stored_of_row_.size()))
    if (const int32_t s = stored_of_row_[static_cast<size_t>(near_row)]; s >= 0) {
      const Stored& t = stored_[static_cast<size_t>(s)];
      found = nearest_on_triangle(p, t.a, t.b, t.c);
      best = (found.point - p).squaredNorm();
      row = t.row;
    }
  // The depth is at most 30 code bits plus log2 of a run of equal codes, well below 128.
  std::array<int32_t, 128> stack;
  size_t top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& n = nodes_[static_cast<size_t>(stack[--top])];
    if (box_distance2(n, p) >= best) continue;
    if (n.count > 0) {
      for (int32_t i = n.first; i < n.first + n.count; ++i) {
        const Stored& t = stored_[static_cast<size_t>(i)];
        const TriangleNearest q = nearest_on_triangle(p, t.a, t.b, t.c);
        if (const double d = (q.point - p).squaredNorm(); d < best) best = d, found = q, row = t.row;
      }
      continue;
    }
    const double dl = box_distance2(nodes_[static_cast<size_t>(n.left)], p);
    const double dr = box_distance2(nodes_[static_cast<size_t>(n.left + 1)], p);
    // The nearer child goes on top, so it is searched first and tightens `best` for the other.
    const int32_t near = dl <= dr ? n.left : n.left + 1, far = dl <= dr ? n.left + 1 : n.left;
    if (std::max(dl, dr) < best) stack[top++] = far;
    if (std::min(dl, dr) < best) stack[top++] = near;
  }
  return {.point = found.point, .row = row, .feature = found.feature, .distance = std::sqrt(best)};
}

}  // namespace msk::geometry
