// The harmonic field: clamped cotangent weights per edge and an AMD order of the vertex graph
// (the mesh's half), then the Laplacian restricted to the free vertices, numbered in that order,
// its coupling to the two fixed sets and one sparse LDLᵀ factorisation.
#include <fibres/harmonic_field.hpp>

#include <fibres/attachment.hpp>

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

namespace msk::fibres {
namespace {

using Index = Eigen::Index;

/// One undirected edge: its vertices (a < b), its summed weight and how many triangles it has.
struct Edge {
  Index a = 0, b = 0;
  double weight = 0;
  int triangles = 0;
};

/// The cotangent of the corner at `c` of the triangle (a, b, c), capped at ±kMaximumCotangent.
double cotangent(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d u = a - c, v = b - c;
  const double dot = u.dot(v), cross = u.cross(v).norm();
  if (!(cross * kMaximumCotangent > std::abs(dot)))
    return dot > 0 ? kMaximumCotangent : dot < 0 ? -kMaximumCotangent : 0;
  return dot / cross;
}

/// The merged, clamped edges of `mesh`, sorted by (a, b). Throws std::invalid_argument for a
/// boundary edge. The half-edges go into one bucket per lower vertex (a counting sort), so the
/// merge sorts only a handful of entries per vertex.
std::vector<Edge> cotangent_edges(const geometry::TriangleMesh& mesh, Index& clamped) {
  const auto n = static_cast<size_t>(mesh.vertex_count());
  std::vector<size_t> start(n + 1, 0);
  auto proper = [&](Index f) {
    const auto t = mesh.triangles.row(f);
    return t(0) != t(1) && t(1) != t(2) && t(2) != t(0);
  };
  for (Index f = 0; f < mesh.triangle_count(); ++f)
    if (proper(f))
      for (int k = 0; k < 3; ++k)
        ++start[static_cast<size_t>(std::min(mesh.triangles(f, k), mesh.triangles(f, (k + 1) % 3))) + 1];
  for (size_t i = 1; i <= n; ++i) start[i] += start[i - 1];
  std::vector<Edge> half(start[n]);
  std::vector<size_t> fill(start.begin(), start.end() - 1);
  for (Index f = 0; f < mesh.triangle_count(); ++f) {
    if (!proper(f)) continue;
    for (int k = 0; k < 3; ++k) {
      const Index i = mesh.triangles(f, k), j = mesh.triangles(f, (k + 1) % 3), c = mesh.triangles(f, (k + 2) % 3);
      const double w = 0.5 * cotangent(mesh.vertices.row(i).transpose(), mesh.vertices.row(j).transpose(),
                                       mesh.vertices.row(c).transpose());
      half[fill[static_cast<size_t>(std::min(i, j))]++] = {std::min(i, j), std::max(i, j), w, 1};
    }
  }
  std::vector<Edge> edges;
  edges.reserve(half.size() / 2 + 1);
  for (size_t v = 0; v < n; ++v) {
    const auto first = half.begin() + static_cast<std::ptrdiff_t>(start[v]);
    const auto last = half.begin() + static_cast<std::ptrdiff_t>(start[v + 1]);
    std::sort(first, last, [](const Edge& x, const Edge& y) { return x.b < y.b; });
    for (auto e = first; e != last; ++e) {
      if (e != first && edges.back().b == e->b) {
        edges.back().weight += e->weight;
        ++edges.back().triangles;
      } else {
        edges.push_back(*e);
      }
    }
  }
  const auto open = std::count_if(edges.begin(), edges.end(), [](const Edge& e) { return e.triangles == 1; });
  if (open > 0) {
    const auto first = std::find_if(edges.begin(), edges.end(), [](const Edge& e) { return e.triangles == 1; });
    throw std::invalid_argument("harmonic field: the muscle mesh is open: " + std::to_string(open) +
                                " boundary edges (first " + std::to_string(first->a) + "-" + std::to_string(first->b) +
                                ")");
  }
  clamped = 0;
  for (Edge& e : edges)
    if (e.weight < kMinimumEdgeWeight) e.weight = kMinimumEdgeWeight, ++clamped;
  return edges;
}

/// 0 for origin, 1 for insertion, -1 for free vertices. Throws for empty, out-of-range or
/// overlapping sets.
std::vector<int> vertex_roles(Index n, const std::vector<Index>& origin, const std::vector<Index>& insertion) {
  if (origin.empty()) throw std::invalid_argument("harmonic field: the origin vertex set is empty");
  if (insertion.empty()) throw std::invalid_argument("harmonic field: the insertion vertex set is empty");
  check_attachments_disjoint(origin, insertion);
  std::vector<int> role(static_cast<size_t>(n), -1);
  for (const auto& [set, r] : {std::pair{&origin, 0}, std::pair{&insertion, 1}})
    for (const Index v : *set) {
      if (v < 0 || v >= n)
        throw std::invalid_argument(std::string("harmonic field: ") + (r == 0 ? "origin" : "insertion") + " vertex " +
                                    std::to_string(v) + " is out of range (" + std::to_string(n) + " vertices)");
      role[static_cast<size_t>(v)] = r;
    }
  return role;
}

/// Throws std::invalid_argument naming the first vertex no path of edges joins to a fixed one.
void check_reachable(Index n, const std::vector<Edge>& edges, const std::vector<int>& role) {
  std::vector<Index> start(static_cast<size_t>(n) + 1, 0), adjacent(2 * edges.size());
  for (const Edge& e : edges) ++start[static_cast<size_t>(e.a) + 1], ++start[static_cast<size_t>(e.b) + 1];
  for (size_t i = 1; i < start.size(); ++i) start[i] += start[i - 1];
  std::vector<Index> fill(start.begin(), start.end() - 1);
  for (const Edge& e : edges) {
    adjacent[static_cast<size_t>(fill[static_cast<size_t>(e.a)]++)] = e.b;
    adjacent[static_cast<size_t>(fill[static_cast<size_t>(e.b)]++)] = e.a;
  }
  std::vector<char> seen(static_cast<size_t>(n), 0);
  std::vector<Index> stack;
  for (Index v = 0; v < n; ++v)
    if (role[static_cast<size_t>(v)] >= 0) seen[static_cast<size_t>(v)] = 1, stack.push_back(v);
  while (!stack.empty()) {
    const Index v = stack.back();
    stack.pop_back();
    for (Index k = start[static_cast<size_t>(v)]; k < start[static_cast<size_t>(v) + 1]; ++k) {
      const Index w = adjacent[static_cast<size_t>(k)];
      if (seen[static_cast<size_t>(w)] == 0) seen[static_cast<size_t>(w)] = 1, stack.push_back(w);
    }
  }
  const auto it = std::find(seen.begin(), seen.end(), 0);
  if (it == seen.end()) return;
  const auto v = static_cast<size_t>(it - seen.begin());
  const bool unused = start[v] == start[v + 1];
  throw std::invalid_argument("harmonic field: vertex " + std::to_string(v) +
                              (unused ? " is used by no triangle" : " lies in a part of the mesh touching neither") +
                              (unused ? "" : " the origin nor the insertion set") + ": the field is undefined there");
}

}  // namespace

struct CotangentLaplacian::Impl {
  Index vertices = 0;
  std::vector<Edge> edges;  ///< merged and clamped, sorted by (a, b)
  Index clamped = 0;
  std::vector<int> order;  ///< the vertices in elimination order
};

CotangentLaplacian::CotangentLaplacian(const geometry::TriangleMesh& mesh) : impl_(std::make_unique<Impl>()) {
  mesh.check();
  Impl& m = *impl_;
  m.vertices = mesh.vertex_count();
  m.edges = cotangent_edges(mesh, m.clamped);
  // The diagonal and the edges sorted by (a, b), a < b, are the lower triangle's pattern column
  // by column. Eigen's AMD orders a pattern without its diagonal far worse (the LHDL gluteus
  // maximus's factorisation took three times as long).
  const auto n = static_cast<size_t>(m.vertices);
  Eigen::SparseMatrix<double> lower(m.vertices, m.vertices);
  lower.resizeNonZeros(static_cast<Index>(n + m.edges.size()));
  int* outer = lower.outerIndexPtr();
  std::fill(outer, outer + n + 1, 1);
  outer[0] = 0;
  for (const Edge& e : m.edges) ++outer[e.a + 1];
  for (size_t j = 0; j < n; ++j) outer[j + 1] += outer[j];
  std::fill(lower.valuePtr(), lower.valuePtr() + lower.nonZeros(), 1.0);
  std::vector<int> at(outer, outer + n);
  for (size_t j = 0; j < n; ++j) lower.innerIndexPtr()[at[j]++] = static_cast<int>(j);
  for (const Edge& e : m.edges) lower.innerIndexPtr()[at[static_cast<size_t>(e.a)]++] = static_cast<int>(e.b);
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> elimination;
  Eigen::AMDOrdering<int>()(lower.selfadjointView<Eigen::Lower>(), elimination);
  m.order.assign(elimination.indices().data(), elimination.indices().data() + elimination.size());
}

CotangentLaplacian::~CotangentLaplacian() = default;
CotangentLaplacian::CotangentLaplacian(CotangentLaplacian&&) noexcept = default;
CotangentLaplacian& CotangentLaplacian::operator=(CotangentLaplacian&&) noexcept = default;
Eigen::Index CotangentLaplacian::vertex_count() const noexcept { return impl_->vertices; }

struct HarmonicFieldSolver::Impl {
  std::vector<int> role;         ///< per vertex: 0 origin, 1 insertion, -1 free
  std::vector<Index> unknown;    ///< per vertex: its row among the unknowns, -1 if fixed
  Eigen::VectorXd to_origin;     ///< per unknown: summed weight of its edges to origin vertices
  Eigen::VectorXd to_insertion;  ///< per unknown: summed weight of its edges to insertion vertices
  // The unknowns are numbered in the Laplacian's elimination order already.
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower, Eigen::NaturalOrdering<int>> ldlt;
  Index clamped = 0;
};

HarmonicFieldSolver::HarmonicFieldSolver(const geometry::TriangleMesh& mesh, const std::vector<Index>& origin,
                                         const std::vector<Index>& insertion)
    : HarmonicFieldSolver(CotangentLaplacian(mesh), origin, insertion) {}

HarmonicFieldSolver::HarmonicFieldSolver(const CotangentLaplacian& laplacian, const std::vector<Index>& origin,
                                         const std::vector<Index>& insertion)
    : impl_(std::make_unique<Impl>()) {
  const CotangentLaplacian::Impl& l = *laplacian.impl_;
  const Index n = l.vertices;
  const auto& edges = l.edges;
  Impl& m = *impl_;
  m.clamped = l.clamped;
  m.role = vertex_roles(n, origin, insertion);
  check_reachable(n, edges, m.role);
  m.unknown.assign(static_cast<size_t>(n), -1);
  Index free = 0;
  for (const int v : l.order)
    if (m.role[static_cast<size_t>(v)] < 0) m.unknown[static_cast<size_t>(v)] = free++;
  m.to_origin = m.to_insertion = Eigen::VectorXd::Zero(free);
  if (free == 0) return;
  // The lower triangle only (the factorisation reads no more), compressed by column directly:
  // each column's diagonal, then the later unknowns it shares an edge with.
  Eigen::SparseMatrix<double> laplacian_matrix(free, free);
  int* outer = laplacian_matrix.outerIndexPtr();
  std::fill(outer, outer + free + 1, 1);
  outer[0] = 0;
  for (const Edge& e : edges) {
    const Index ia = m.unknown[static_cast<size_t>(e.a)], ib = m.unknown[static_cast<size_t>(e.b)];
    if (ia >= 0 && ib >= 0) ++outer[std::min(ia, ib) + 1];
  }
  for (Index j = 0; j < free; ++j) outer[j + 1] += outer[j];
  laplacian_matrix.resizeNonZeros(outer[free]);
  int* row = laplacian_matrix.innerIndexPtr();
  double* value = laplacian_matrix.valuePtr();
  std::vector<int> at(outer, outer + free);
  for (Index j = 0; j < free; ++j)
    row[at[static_cast<size_t>(j)]] = static_cast<int>(j), value[at[static_cast<size_t>(j)]++] = 0;
  for (const Edge& e : edges) {
    const Index ia = m.unknown[static_cast<size_t>(e.a)], ib = m.unknown[static_cast<size_t>(e.b)];
    if (ia >= 0) value[outer[ia]] += e.weight;
    if (ib >= 0) value[outer[ib]] += e.weight;
    if (ia >= 0 && ib >= 0) {
      const auto k = static_cast<size_t>(at[static_cast<size_t>(std::min(ia, ib))]++);
      row[k] = static_cast<int>(std::max(ia, ib)), value[k] = -e.weight;
    } else if (ia >= 0 || ib >= 0) {
      const Index unknown = ia >= 0 ? ia : ib;
      (m.role[static_cast<size_t>(ia >= 0 ? e.b : e.a)] == 0 ? m.to_origin : m.to_insertion)(unknown) += e.weight;
    }
  }
  // Rows ascending within each column, as a compressed matrix must have them.
  for (Index j = 0; j < free; ++j) {
    for (int k = outer[j] + 2; k < outer[j + 1]; ++k)
      for (int i = k; i > outer[j] + 1 && row[i - 1] > row[i]; --i)
        std::swap(row[i - 1], row[i]), std::swap(value[i - 1], value[i]);
  }
  m.ldlt.compute(laplacian_matrix);
  if (m.ldlt.info() != Eigen::Success)
    throw std::runtime_error("harmonic field: the factorisation of the " + std::to_string(free) + "x" +
                             std::to_string(free) + " Laplacian failed");
}

HarmonicFieldSolver::~HarmonicFieldSolver() = default;
HarmonicFieldSolver::HarmonicFieldSolver(HarmonicFieldSolver&&) noexcept = default;
HarmonicFieldSolver& HarmonicFieldSolver::operator=(HarmonicFieldSolver&&) noexcept = default;

Eigen::VectorXd HarmonicFieldSolver::solve() const { return solve(0.0, 1.0); }

Eigen::VectorXd HarmonicFieldSolver::solve(double origin_value, double insertion_value) const {
  if (!std::isfinite(origin_value) || !std::isfinite(insertion_value))
    throw std::invalid_argument("harmonic field: the fixed values must be finite");
  const Impl& m = *impl_;
  Eigen::VectorXd x;
  if (m.to_origin.size() > 0) {
    x = m.ldlt.solve(origin_value * m.to_origin + insertion_value * m.to_insertion);
    if (m.ldlt.info() != Eigen::Success || !x.allFinite())
      throw std::runtime_error("harmonic field: the back-substitution failed");
  }
  // The exact solution lies within [lo, hi] (maximum principle); clamping drops rounding only.
  const double lo = std::min(origin_value, insertion_value), hi = std::max(origin_value, insertion_value);
  x = x.cwiseMax(lo).cwiseMin(hi);
  Eigen::VectorXd field(static_cast<Index>(m.role.size()));
  for (size_t v = 0; v < m.role.size(); ++v)
    field(static_cast<Index>(v)) = m.role[v] == 0 ? origin_value : m.role[v] == 1 ? insertion_value : x(m.unknown[v]);
  return field;
}

Eigen::Index HarmonicFieldSolver::vertex_count() const noexcept { return static_cast<Index>(impl_->role.size()); }
Eigen::Index HarmonicFieldSolver::free_vertex_count() const noexcept { return impl_->to_origin.size(); }
Eigen::Index HarmonicFieldSolver::clamped_edge_count() const noexcept { return impl_->clamped; }

Eigen::VectorXd harmonic_field(const geometry::TriangleMesh& mesh, const std::vector<Eigen::Index>& origin,
                               const std::vector<Eigen::Index>& insertion) {
  return HarmonicFieldSolver(mesh, origin, insertion).solve();
}

}  // namespace msk::fibres
