// The decomposition pipeline of seed 001: areas → field → contours → template mapping →
// attachment ends → smoothing.
#include <fibres/decomposition.hpp>

#include <fibres/attachment.hpp>
#include <fibres/harmonic_field.hpp>
#include <fibres/isolines.hpp>
#include <fibres/mean_value.hpp>
#include <geometry/aabb_tree.hpp>

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <chrono>
#include <limits>
#include <stdexcept>
#include <string>

namespace msk::fibres {
namespace {

/// A contour ready for mapping: its points, centroid and the index where mapping starts.
struct Section {
  std::vector<Eigen::Vector3d> points;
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

/// The longest isoline at every level (several loops are counted), resampled evenly.
std::vector<Section> contours(const geometry::TriangleMesh& mesh, const Eigen::VectorXd& field,
                              const std::vector<double>& levels, int samples, int& multi_loop) {
  std::vector<Section> out;
  for (const double level : levels) {
    const auto loops = isolines(mesh, field, level);
    if (loops.empty()) throw std::invalid_argument("decompose: no contour at field level " + std::to_string(level));
    multi_loop += loops.size() > 1;
    Section s;
    s.points = resample_closed(loops.front().points, samples);
    s.centre = centroid(s.points);
    out.push_back(std::move(s));
  }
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
    if (area.dot(a) < 0) std::reverse(s.points.begin(), s.points.end());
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

/// (¼, ½, ¼) passes over the points between the first and last contour points (the ends lie on
/// the bones, and averaging towards them would pull the next points out of the muscle); a
/// point that smoothing would move out of the muscle stays where it was.
void smooth(std::vector<Eigen::Vector3d>& p, int iterations, const geometry::AabbTree& muscle) {
  for (int it = 0; it < iterations; ++it) {
    const std::vector<Eigen::Vector3d> q = p;
    for (size_t k = 2; k + 2 < p.size(); ++k) {
      p[k] = 0.25 * q[k - 1] + 0.5 * q[k] + 0.25 * q[k + 1];
      if (muscle.signed_distance(p[k]).value > 0 && muscle.signed_distance(q[k]).value <= 0) p[k] = q[k];
    }
  }
}

double length(const std::vector<Eigen::Vector3d>& p) {
  double l = 0;
  for (size_t k = 1; k < p.size(); ++k) l += (p[k] - p[k - 1]).norm();
  return l;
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
  out.fibres.assign(static_cast<size_t>(options.fibres), Fibre{});
  for (size_t i = 0; i < sections.size(); ++i) {
    const auto mapped = map_section(template_sections.section(static_cast<int>(i)), sections[i].points,
                                    options.contour_samples, sections[i].start);
    for (size_t k = 0; k < mapped.size(); ++k) out.fibres[k].points.push_back(mapped[k]);
  }
  const geometry::AabbTree tree(muscle);
  for (auto& f : out.fibres) {
    // The end contours hug the attachment patches; the fibre ends go onto the areas themselves.
    f.points.front() = nearest(origin_area, f.points.front());
    f.points.back() = nearest(insertion_area, f.points.back());
    smooth(f.points, options.smoothing_iterations, tree);
    f.length_m = length(f.points);
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace msk::fibres
