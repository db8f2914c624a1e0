// The two explicit methods: marker-pair scaling (seed 004 §3.2.4) and thin-plate splines
// (seed 002). Both are a map of space; meshes and points are simply sent through it.
#include "deformation.hpp"

#include <scaling/thin_plate_spline.hpp>

#include <memory>

namespace msk::scaling::detail {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

std::vector<const Target*> targets_of(const Targets& t, const std::string& region) {
  std::vector<const Target*> out;
  for (const auto& p : t.points)
    if (p.region == region) out.push_back(&p);
  return out;
}

// Mean ratio of patient to atlas distance over every landmark pair of the region (pairs
// closer than 1 cm in the atlas say little about size and are skipped).
std::optional<double> pair_scale(const std::vector<const Target*>& points) {
  double sum = 0;
  int pairs = 0;
  for (size_t i = 0; i < points.size(); ++i)
    for (size_t j = i + 1; j < points.size(); ++j) {
      const double da = (points[i]->atlas - points[j]->atlas).norm();
      if (da < 0.01) continue;
      sum += (points[i]->target - points[j]->target).norm() / da;
      ++pairs;
    }
  if (pairs == 0) return std::nullopt;
  return sum / pairs;
}

Deformation from_fields(const SurfaceSet& set, std::map<std::string, Affine> fields) {
  const model::PatientModel& atlas = set.model();
  Deformation out;
  const auto guides = vertex_guides(set, fields);
  size_t k = 0;
  for (const auto& part : atlas.meshes) {
    geometry::VertexMatrix v(part.mesh.vertex_count(), 3);
    for (Eigen::Index i = 0; i < v.rows(); ++i)
      v.row(i) = guides[k++](part.mesh.vertices.row(i).transpose()).transpose();
    out.meshes.push_back(std::move(v));
    out.vertices += part.mesh.vertex_count();
  }
  auto shared = std::make_shared<std::map<std::string, Affine>>(std::move(fields));
  out.point = [shared](const Vector3d& p, const std::string& region) { return field_of(*shared, region)(p); };
  out.jacobian = [shared](const Vector3d&, const std::string& region) { return field_of(*shared, region).a; };
  return out;
}

}  // namespace

Deformation marker_pair_deformation(const SurfaceSet& set, const Targets& targets) {
  const model::PatientModel& atlas = set.model();
  std::map<std::string, Affine> fields;
  std::map<std::string, double> scales;
  for (const model::Region* r : regions_parent_first(atlas)) {
    const auto mine = targets_of(targets, r->name);
    const auto s = pair_scale(mine);
    const double scale = s ? *s : (r->parent.empty() ? 1.0 : scales.at(r->parent));
    scales[r->name] = scale;
    const model::Joint* joint = nullptr;
    for (const auto& j : atlas.joints)
      if (j.child_region == r->name) joint = &j;
    Affine f{.a = scale * Matrix3d::Identity()};
    if (joint != nullptr && fields.count(joint->parent_region)) {
      // Scaled about the joint centre, which stays where the parent puts it.
      f.b = fields.at(joint->parent_region)(joint->centre) - scale * joint->centre;
    } else {
      // Scaled about the landmarks' centroid, which goes to the targets' centroid.
      Vector3d ca = Vector3d::Zero(), ct = Vector3d::Zero();
      for (const Target* t : mine) {
        ca += t->atlas;
        ct += t->target;
      }
      if (!mine.empty()) f.b = ct / static_cast<double>(mine.size()) - scale * ca / static_cast<double>(mine.size());
    }
    fields[r->name] = f;
  }
  return from_fields(set, std::move(fields));
}

namespace {

struct TpsSet {
  std::shared_ptr<ThinPlateSpline> bone, muscle, point;
};

TpsSet fit_tps(const Targets& targets, const ThinPlateSplineOptions& o) {
  Eigen::Matrix<double, Eigen::Dynamic, 3> src(0, 3), dst(0, 3);
  std::vector<double> w;
  for (const auto& t : targets.points) {
    bool duplicate = false;
    for (Eigen::Index i = 0; i < src.rows(); ++i)
      duplicate = duplicate || (src.row(i).transpose() - t.atlas).norm() < 1e-9;
    if (duplicate) continue;  // e.g. a joint centre seen from both of its regions
    src.conservativeResize(src.rows() + 1, 3);
    dst.conservativeResize(dst.rows() + 1, 3);
    src.row(src.rows() - 1) = t.atlas.transpose();
    dst.row(dst.rows() - 1) = t.target.transpose();
    w.push_back(t.weight);
  }
  return {std::make_shared<ThinPlateSpline>(src, dst, o.bone_lambda, w),
          std::make_shared<ThinPlateSpline>(src, dst, o.muscle_lambda, w),
          std::make_shared<ThinPlateSpline>(src, dst, o.point_lambda, w)};
}

}  // namespace

Deformation tps_deformation(const model::PatientModel& atlas, const Targets& targets, const ThinPlateSplineOptions& o) {
  const TpsSet tps = fit_tps(targets, o);
  Deformation out;
  for (const auto& part : atlas.meshes) {
    geometry::VertexMatrix v = part.mesh.vertices;
    (part.kind == model::PartKind::muscle ? *tps.muscle : *tps.bone).warp(v);
    out.meshes.push_back(std::move(v));
    out.vertices += part.mesh.vertex_count();
  }
  auto point = tps.point;
  out.point = [point](const Vector3d& p, const std::string&) { return (*point)(p); };
  out.jacobian = [point](const Vector3d& p, const std::string&) { return point->jacobian(p); };
  return out;
}

}  // namespace msk::scaling::detail
