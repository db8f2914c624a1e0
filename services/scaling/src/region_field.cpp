#include "region_field.hpp"

#include <Eigen/Dense>

namespace msk::scaling::detail {

using Eigen::Matrix3d;
using Eigen::Vector3d;

Matrix3d closest_rotation(const Matrix3d& m) {
  Eigen::JacobiSVD<Matrix3d> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Matrix3d d = Matrix3d::Identity();
  d(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * d * svd.matrixV().transpose();
}

Affine fit_regularised_affine(const std::vector<const Target*>& points, double regularisation) {
  Affine out;
  if (points.empty()) return out;
  double wsum = 0;
  Vector3d ca = Vector3d::Zero(), ct = Vector3d::Zero();
  for (const Target* p : points) {
    wsum += p->weight;
    ca += p->weight * p->atlas;
    ct += p->weight * p->target;
  }
  ca /= wsum;
  ct /= wsum;
  if (points.size() < 3) {
    out.b = ct - ca;
    return out;
  }
  Matrix3d saa = Matrix3d::Zero(), sta = Matrix3d::Zero();
  double spread_a = 0, spread_t = 0;
  for (const Target* p : points) {
    const Vector3d a = p->atlas - ca, t = p->target - ct;
    saa += p->weight * a * a.transpose();
    sta += p->weight * t * a.transpose();
    spread_a += p->weight * a.squaredNorm();
    spread_t += p->weight * t.squaredNorm();
  }
  // Umeyama similarity: the map the regulariser pulls towards.
  const Matrix3d r = closest_rotation(sta);
  const double s = spread_a > 0 ? std::sqrt(spread_t / spread_a) : 1.0;
  const double mu = regularisation * saa.trace() / 3.0;
  out.a = (sta + mu * s * r) * (saa + mu * Matrix3d::Identity()).inverse();
  out.b = ct - out.a * ca;
  return out;
}

std::map<std::string, Affine> region_fields(const model::PatientModel& atlas, const Targets& targets,
                                            double regularisation) {
  std::map<std::string, Affine> out;
  for (const model::Region* r : regions_parent_first(atlas)) {
    std::vector<const Target*> mine;
    for (const auto& t : targets.points)
      if (t.region == r->name) mine.push_back(&t);
    if (mine.size() < 3 && !r->parent.empty()) {
      out[r->name] = out.at(r->parent);
      continue;
    }
    out[r->name] = fit_regularised_affine(mine, regularisation);
  }
  return out;
}

}  // namespace msk::scaling::detail
