#include "targets.hpp"

#include "region_field.hpp"

#include <model/errors.hpp>

#include <Eigen/SVD>

#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

namespace msk::scaling::detail {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

struct Rigid {
  Matrix3d r = Matrix3d::Identity();
  Vector3d t = Vector3d::Zero();
  Vector3d operator()(const Vector3d& p) const { return r * p + t; }
};

// Second singular value / first of the (centred) point spread: 0 for collinear points.
double spread_ratio(const std::vector<Vector3d>& u, const std::vector<double>& w) {
  Matrix3d c = Matrix3d::Zero();
  for (size_t i = 0; i < u.size(); ++i) c += w[i] * u[i] * u[i].transpose();
  const Eigen::JacobiSVD<Matrix3d> svd(c);
  const auto s = svd.singularValues();
  return s[0] > 0 ? std::sqrt(s[1] / s[0]) : 0.0;
}

struct Pairs {
  std::vector<Vector3d> patient, atlas;
  std::vector<double> weight;
};

// Rigid map of patient points onto atlas points (weighted, centred).
Rigid fit_rigid(const Pairs& p, const std::string& region) {
  if (p.patient.size() < 3)
    throw std::invalid_argument("region '" + region + "' has " + std::to_string(p.patient.size()) +
                                " patient landmarks; at least 3 non-collinear are needed to align it");
  double wsum = 0;
  Vector3d cp = Vector3d::Zero(), ca = Vector3d::Zero();
  for (size_t i = 0; i < p.patient.size(); ++i) {
    wsum += p.weight[i];
    cp += p.weight[i] * p.patient[i];
    ca += p.weight[i] * p.atlas[i];
  }
  cp /= wsum;
  ca /= wsum;
  std::vector<Vector3d> u;
  Matrix3d h = Matrix3d::Zero();
  for (size_t i = 0; i < p.patient.size(); ++i) {
    u.push_back(p.patient[i] - cp);
    h += p.weight[i] * (p.patient[i] - cp) * (p.atlas[i] - ca).transpose();
  }
  if (spread_ratio(u, p.weight) < 1e-3)
    throw std::invalid_argument("region '" + region +
                                "': the patient landmarks are collinear (a degenerate target configuration)");
  Rigid out;
  out.r = closest_rotation(h.transpose());  // Kabsch: h = Σ patient·atlasᵀ
  out.t = ca - out.r * cp;
  return out;
}

// Rotation about a pinned joint centre: patient centre `cp` goes to `target_centre`.
Rigid fit_pinned(const Pairs& p, const Vector3d& cp, const Vector3d& ca, const Vector3d& target_centre,
                 const std::string& region) {
  std::vector<Vector3d> u;
  Matrix3d h = Matrix3d::Zero();
  for (size_t i = 0; i < p.patient.size(); ++i) {
    u.push_back(p.patient[i] - cp);
    h += p.weight[i] * (p.patient[i] - cp) * (p.atlas[i] - ca).transpose();
  }
  if (u.size() < 2 || spread_ratio(u, p.weight) < 1e-3)
    throw std::invalid_argument(
        "region '" + region +
        "': besides the joint centre, at least 2 landmarks not in line with it are needed to align it");
  Rigid out;
  out.r = closest_rotation(h.transpose());  // Kabsch: h = Σ patient·atlasᵀ
  out.t = target_centre - out.r * cp;
  return out;
}

// Atlas landmarks by name: one name may sit in several regions (a joint centre seen from
// both of its bones); a patient landmark then sets all of them.
std::multimap<std::string, const model::Region*> atlas_points(const model::PatientModel& atlas) {
  std::multimap<std::string, const model::Region*> out;
  for (const auto& r : atlas.regions) {
    std::set<std::string> here;
    for (const auto& l : r.landmarks) {
      if (!here.insert(l.name).second)
        throw model::ModelError("atlas region '" + r.name + "' has two landmarks named '" + l.name + "'");
      out.emplace(l.name, &r);
    }
  }
  return out;
}

Vector3d atlas_position(const model::Region& r, const std::string& name) {
  for (const auto& l : r.landmarks)
    if (l.name == name) return l.position;
  return Vector3d::Zero();
}

}  // namespace

std::vector<const model::Region*> regions_parent_first(const model::PatientModel& model) {
  std::vector<const model::Region*> out;
  std::set<std::string> placed;
  while (out.size() < model.regions.size()) {
    const size_t before = out.size();
    for (const auto& r : model.regions)
      if (!placed.count(r.name) && (r.parent.empty() || placed.count(r.parent))) {
        out.push_back(&r);
        placed.insert(r.name);
      }
    if (out.size() == before)
      throw model::ModelError("regions: an unknown parent or a cycle among the regions' parents");
  }
  return out;
}

Targets align_targets(const model::PatientModel& atlas, const PatientLandmarks& patient) {
  const auto points = atlas_points(atlas);
  std::map<std::string, std::vector<const PatientLandmark*>> by_region;
  std::set<std::string> seen;
  for (const auto& l : patient.landmarks) {
    if (!seen.insert(l.name).second)
      throw std::invalid_argument(patient.source + ": landmark '" + l.name + "' given twice");
    if (!l.position.allFinite())
      throw std::invalid_argument(patient.source + ": landmark '" + l.name + "' is not finite");
    if (!(l.weight > 0)) throw std::invalid_argument(patient.source + ": landmark '" + l.name + "' has a weight <= 0");
    const auto [first, last] = points.equal_range(l.name);
    if (first == last)
      throw std::invalid_argument(patient.source + ": landmark '" + l.name + "' is not an atlas landmark");
    for (auto it = first; it != last; ++it) by_region[it->second->name].push_back(&l);
  }
  Targets out;
  std::map<std::string, Rigid> aligned;
  for (const model::Region* region : regions_parent_first(atlas)) {
    const auto& mine = by_region[region->name];
    Pairs pairs;
    const model::Joint* joint = nullptr;
    for (const auto& j : atlas.joints)
      if (j.child_region == region->name) joint = &j;
    const PatientLandmark* centre = nullptr;
    for (const PatientLandmark* l : mine) {
      const Vector3d a = atlas_position(*region, l->name);
      if (joint != nullptr && (a - joint->centre).norm() < 1e-6) {
        centre = l;
        continue;
      }
      pairs.patient.push_back(l->position);
      pairs.atlas.push_back(a);
      pairs.weight.push_back(l->weight);
    }
    Rigid t;
    Vector3d centre_target = Vector3d::Zero();
    const bool pinned = centre != nullptr && aligned.count(joint->parent_region) > 0;
    if (pinned) {
      centre_target = aligned.at(joint->parent_region)(centre->position);
      t = fit_pinned(pairs, centre->position, joint->centre, centre_target, region->name);
      // The parent's bone around the joint (the socket) follows the same centre.
      out.points.push_back({.name = joint->name + "@" + joint->parent_region,
                            .region = joint->parent_region,
                            .atlas = joint->centre,
                            .target = centre_target,
                            .kind = LandmarkKind::derived,
                            .weight = centre->weight});
    } else if (mine.empty() && !region->parent.empty()) {
      t = aligned.at(region->parent);
      out.warnings.push_back("region '" + region->name + "' has no patient landmarks: it follows region '" +
                             region->parent + "'");
    } else {
      if (centre != nullptr) {
        pairs.patient.push_back(centre->position);
        pairs.atlas.push_back(joint->centre);
        pairs.weight.push_back(centre->weight);
      }
      t = fit_rigid(pairs, region->name);
    }
    aligned[region->name] = t;
    for (const PatientLandmark* l : mine) {
      const Vector3d a = atlas_position(*region, l->name);
      const Vector3d target = pinned && l == centre ? centre_target : t(l->position);
      out.points.push_back({.name = l->name,
                            .region = region->name,
                            .atlas = a,
                            .target = target,
                            .kind = l->kind,
                            .skin_offset_m = l->skin_offset_m,
                            .weight = l->weight});
    }
  }
  return out;
}

}  // namespace msk::scaling::detail
