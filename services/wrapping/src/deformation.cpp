// MuscleDeformer: validation, binding of the rest surface to its lines and attachment areas,
// assembly and factorisation of the system (once per muscle).
#include "deformation_impl.hpp"

#include <geometry/validation.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>
#include <string>

namespace msk::wrapping {

namespace detail {

void check_pose(const model::Pose& p, const char* what) {
  if (!p.rotation.coeffs().allFinite() || !p.translation.allFinite())
    throw std::invalid_argument(std::string("MuscleDeformer::deform: the ") + what + " motion is not finite");
  if (std::abs(p.rotation.norm() - 1) > 1e-6)
    throw std::invalid_argument(std::string("MuscleDeformer::deform: the ") + what +
                                " motion's rotation is not a unit quaternion");
}

std::vector<Eigen::Vector3d> resampled(const std::vector<Eigen::Vector3d>& line, int n, size_t index,
                                       const char* where) {
  try {
    return resample_polyline(line, n);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(where) + ": line " + std::to_string(index) + ": " + e.what());
  }
}

}  // namespace detail

MuscleDeformer::MuscleDeformer(const geometry::TriangleMesh& rest,
                               const std::vector<std::vector<Eigen::Vector3d>>& rest_lines,
                               const std::vector<model::Landmark>& origin_area,
                               const std::vector<model::Landmark>& insertion_area, const DeformationOptions& options)
    : impl_(std::make_unique<Impl>()) {
  constexpr const char* kWhere = "MuscleDeformer";
  Impl& m = *impl_;
  m.options = options;
  const auto& o = options;
  if (!(o.attachment_radius_m >= 0) || !(o.attachment_weight > 0) || !(o.guidance_weight > 0) ||
      !(o.collision_weight > 0) || !(o.collision_margin_m >= 0) || !(o.attachment_band_m >= 0) || o.line_points < 2 ||
      !(o.obstacle_grid_m >= 0) ||
      o.volume_iterations < 0 || o.collision_passes < 0 || o.collision_rings < 0 || o.untangle_iterations < 0 ||
      !(o.volume_tolerance_percent >= 0))
    throw std::invalid_argument(
        "MuscleDeformer: options out of range (weights must be positive, radius, margin "
        "and tolerance non-negative, line_points >= 2, counts non-negative)");
  rest.check();
  const auto report = geometry::validate(rest, {.self_intersections = false});
  if (!report.closed || report.boundary_edge_count > 0)
    throw std::invalid_argument("MuscleDeformer: the rest mesh is not closed (" +
                                std::to_string(report.boundary_edge_count) + " boundary edges)");
  if (!(report.volume_m3 > 0))
    throw std::invalid_argument("MuscleDeformer: the rest mesh encloses no positive volume (inward oriented?)");
  if (rest_lines.empty()) throw std::invalid_argument("MuscleDeformer: no lines of action");
  if (origin_area.empty() || insertion_area.empty())
    throw std::invalid_argument(std::string("MuscleDeformer: the ") + (origin_area.empty() ? "origin" : "insertion") +
                                " area has no points");
  for (const auto* area : {&origin_area, &insertion_area})
    for (const auto& l : *area)
      if (!l.position.allFinite())
        throw std::invalid_argument("MuscleDeformer: attachment area point '" + l.name + "' is not finite");

  m.rest = rest.vertices;
  m.triangles = rest.triangles;
  m.rest_volume = detail::volume(m.rest, m.triangles, m.rest.colwise().mean().transpose());
  for (size_t l = 0; l < rest_lines.size(); ++l)
    m.lines.push_back(detail::rest_line(detail::resampled(rest_lines[l], o.line_points, l, kWhere)));

  const auto nv = static_cast<size_t>(m.n());
  m.line_of.resize(nv);
  m.u.resize(nv);
  m.rest_frame_transposed.resize(nv);
  m.rest_tangent.resize(nv);
  m.offset.resize(nv);
  m.attachment.assign(nv, -1);
  m.near_bone.assign(nv, 0);
  m.bone_blend.assign(nv, 0.0);
  std::vector<double> best_o(origin_area.size(), std::numeric_limits<double>::infinity()), best_i = best_o;
  best_i.resize(insertion_area.size(), std::numeric_limits<double>::infinity());
  std::vector<Eigen::Index> near_o(origin_area.size(), -1), near_i(insertion_area.size(), -1);
  for (size_t i = 0; i < nv; ++i) {
    const Eigen::Vector3d x = m.rest.row(static_cast<Eigen::Index>(i)).transpose();
    detail::LineProjection best{0, std::numeric_limits<double>::infinity()};
    for (size_t l = 0; l < m.lines.size(); ++l) {
      const auto p = detail::project(m.lines[l], x);
      if (p.distance < best.distance) {
        best = p;
        m.line_of[i] = static_cast<int>(l);
      }
    }
    m.u[i] = best.u;
    Eigen::Vector3d p;
    Eigen::Matrix3d frame;
    detail::evaluate(m.lines[static_cast<size_t>(m.line_of[i])], best.u, p, frame);
    m.rest_frame_transposed[i] = frame.transpose();
    m.rest_tangent[i] = frame.col(0);
    m.offset[i] = frame.transpose() * (x - p);
    double d_o = std::numeric_limits<double>::infinity(), d_i = d_o;
    for (size_t a = 0; a < origin_area.size(); ++a) {
      const double d = (origin_area[a].position - x).norm();
      d_o = std::min(d_o, d);
      if (d < best_o[a]) best_o[a] = d, near_o[a] = static_cast<Eigen::Index>(i);
    }
    for (size_t a = 0; a < insertion_area.size(); ++a) {
      const double d = (insertion_area[a].position - x).norm();
      d_i = std::min(d_i, d);
      if (d < best_i[a]) best_i[a] = d, near_i[a] = static_cast<Eigen::Index>(i);
    }
    if (std::min(d_o, d_i) <= o.attachment_radius_m) m.attachment[i] = d_o <= d_i ? 0 : 1;
  }
  for (const Eigen::Index v : near_o)
    if (m.attachment[static_cast<size_t>(v)] < 0) m.attachment[static_cast<size_t>(v)] = 0;
  for (const Eigen::Index v : near_i)
    if (m.attachment[static_cast<size_t>(v)] < 0) m.attachment[static_cast<size_t>(v)] = 1;
  m.blend_band();

  std::map<std::pair<Eigen::Index, Eigen::Index>, int> seen;
  for (Eigen::Index f = 0; f < m.triangles.rows(); ++f)
    for (int k = 0; k < 3; ++k) {
      Eigen::Index a = m.triangles(f, k), b = m.triangles(f, (k + 1) % 3);
      if (a == b) continue;
      if (a > b) std::swap(a, b);
      if (seen.emplace(std::make_pair(a, b), 0).second) m.edges.push_back({a, b});
    }
  for (const auto& [a, b] : m.edges) m.edge_vector.push_back((m.rest.row(a) - m.rest.row(b)).transpose());
  m.rest_normals = detail::triangle_normals(m.rest, m.triangles);
  m.fan_start.assign(nv + 1, 0);
  for (Eigen::Index f = 0; f < m.triangles.size(); ++f) ++m.fan_start[static_cast<size_t>(m.triangles.data()[f]) + 1];
  for (size_t i = 0; i < nv; ++i) m.fan_start[i + 1] += m.fan_start[i];
  m.fan.resize(static_cast<size_t>(m.fan_start[nv]));
  std::vector<int32_t> fill(m.fan_start.begin(), m.fan_start.end() - 1);
  for (Eigen::Index f = 0; f < m.triangles.rows(); ++f)
    for (int k = 0; k < 3; ++k) m.fan[static_cast<size_t>(fill[static_cast<size_t>(m.triangles(f, k))]++)] = static_cast<int32_t>(f);
  m.neighbours.resize(nv);
  for (const auto& [a, b] : m.edges) {
    m.neighbours[static_cast<size_t>(a)].push_back(b);
    m.neighbours[static_cast<size_t>(b)].push_back(a);
  }

  std::vector<Eigen::Triplet<double>> t;
  t.reserve(m.edges.size() * 4 + nv);
  for (const auto& [a, b] : m.edges) {
    t.emplace_back(a, a, 1.0);
    t.emplace_back(b, b, 1.0);
    t.emplace_back(a, b, -1.0);
    t.emplace_back(b, a, -1.0);
  }
  for (size_t i = 0; i < nv; ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    t.emplace_back(r, r, o.guidance_weight + (m.attachment[i] >= 0 ? o.attachment_weight : 0.0));
  }
  Eigen::SparseMatrix<double> a(m.n(), m.n());
  a.setFromTriplets(t.begin(), t.end());
  try {
    m.system.emplace(a);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error("MuscleDeformer: the " + std::to_string(m.n()) + "-vertex system: " + e.what());
  }
}

void MuscleDeformer::Impl::blend_band() {
  Impl& m = *this;
  std::vector<Eigen::Index> attached;
  for (size_t i = 0; i < m.attachment.size(); ++i)
    if (m.attachment[i] >= 0) attached.push_back(static_cast<Eigen::Index>(i));
  const double band = m.options.attachment_band_m;
  for (size_t i = 0; i < m.attachment.size(); ++i) {
    if (m.attachment[i] >= 0 || !(band > 0)) continue;
    double best = std::numeric_limits<double>::infinity();
    for (const Eigen::Index a : attached) {
      const double d = (m.rest.row(a) - m.rest.row(static_cast<Eigen::Index>(i))).norm();
      if (d < best) {
        best = d;
        m.near_bone[i] = m.attachment[static_cast<size_t>(a)];
      }
    }
    const double t = std::clamp(1 - best / band, 0.0, 1.0);
    m.bone_blend[i] = t * t * (3 - 2 * t);  // no kink at either edge of the band
  }
}

MuscleDeformer::~MuscleDeformer() = default;
MuscleDeformer::MuscleDeformer(MuscleDeformer&&) noexcept = default;
MuscleDeformer& MuscleDeformer::operator=(MuscleDeformer&&) noexcept = default;
std::vector<double> MuscleDeformer::clearance(const geometry::AabbTree& bone) const {
  if (!bone.closed()) throw std::invalid_argument("MuscleDeformer::clearance: the bone is not a closed surface");
  std::vector<double> c(static_cast<size_t>(impl_->n()));
  for (Eigen::Index i = 0; i < impl_->n(); ++i)
    c[static_cast<size_t>(i)] = std::max(0.0, bone.signed_distance(impl_->rest.row(i).transpose()).value);
  return c;
}

const DeformationOptions& MuscleDeformer::options() const noexcept { return impl_->options; }
double MuscleDeformer::rest_volume_m3() const noexcept { return impl_->rest_volume; }
const std::vector<int>& MuscleDeformer::attachment() const noexcept { return impl_->attachment; }

}  // namespace msk::wrapping
