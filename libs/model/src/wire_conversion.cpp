#include <model/wire_conversion.hpp>

#include "wire_common.hpp"

#include <cmath>
#include <string>

namespace msk::model {
namespace wire = msk::wire;
namespace {
using detail::landmarks;
using detail::vec;

wire::Pose pose(const Pose& p) {
  return {{p.rotation.w(), p.rotation.x(), p.rotation.y(), p.rotation.z()},
          {p.translation.x(), p.translation.y(), p.translation.z()}};
}

Pose pose(const wire::Pose& p, const std::string& where) {
  Eigen::Quaterniond q(p.q[0], p.q[1], p.q[2], p.q[3]);
  const Eigen::Vector3d t(p.t[0], p.t[1], p.t[2]);
  if (!q.coeffs().allFinite() || !t.allFinite() || std::abs(q.norm() - 1.0) > 1e-6)
    throw ModelError(where + ": pose is not a finite unit quaternion and translation");
  return {q.normalized(), t};
}

template <class From, class To>
To cast_enum(From e, uint32_t count, const std::string& where) {
  if (static_cast<uint32_t>(e) >= count) throw ModelError(where + ": enum value out of range");
  return static_cast<To>(e);
}

}  // namespace

wire::ModelInfo to_wire_info(const PatientModel& m) {
  wire::ModelInfo info{.subject = m.subject, .revision = m.revision, .source = m.source};
  for (const auto& r : m.regions) info.regions.push_back(r.name);
  for (const auto& p : m.meshes) info.meshes.push_back(p.name);
  for (const auto& mu : m.muscles) info.muscles.push_back(mu.name);
  return info;
}

wire::MeshPart to_wire(const MeshPart& part, const PatientModel& m) {
  wire::MeshPart w{.subject = m.subject,
                   .part = part.name,
                   .revision = m.revision,
                   .kind = static_cast<wire::PartKind>(part.kind),
                   .region = part.region};
  const auto& v = part.mesh.vertices;
  w.vertices.resize(static_cast<size_t>(v.size()));
  for (Eigen::Index i = 0; i < v.size(); ++i) w.vertices[static_cast<size_t>(i)] = static_cast<float>(v.data()[i]);
  const auto& t = part.mesh.triangles;
  w.triangles.assign(t.data(), t.data() + t.size());
  return w;
}

MeshPart from_wire(const wire::MeshPart& w) {
  const std::string where = "mesh part '" + w.part + "' of '" + w.subject + "'";
  if (w.vertices.size() % 3 != 0 || w.triangles.size() % 3 != 0)
    throw ModelError(where + ": vertex or triangle array length is not a multiple of 3");
  MeshPart part{.name = w.part, .kind = cast_enum<wire::PartKind, PartKind>(w.kind, 4, where), .region = w.region};
  const auto n = static_cast<Eigen::Index>(w.vertices.size() / 3);
  part.mesh.vertices.resize(n, 3);
  for (size_t i = 0; i < w.vertices.size(); ++i) {
    if (!std::isfinite(w.vertices[i])) throw ModelError(where + ": vertex " + std::to_string(i / 3) + " is not finite");
    part.mesh.vertices.data()[i] = w.vertices[i];
  }
  part.mesh.triangles.resize(static_cast<Eigen::Index>(w.triangles.size() / 3), 3);
  for (size_t i = 0; i < w.triangles.size(); ++i) {
    if (w.triangles[i] >= static_cast<uint32_t>(n))
      throw ModelError(where + ": triangle " + std::to_string(i / 3) + " refers to vertex " +
                       std::to_string(w.triangles[i]) + " of " + std::to_string(n));
    part.mesh.triangles.data()[i] = static_cast<int32_t>(w.triangles[i]);
  }
  return part;
}

wire::BodyRegion to_wire(const Region& r, const PatientModel& m) {
  return {.subject = m.subject,
          .name = r.name,
          .revision = m.revision,
          .parent = r.parent,
          .rest_pose = pose(r.rest_pose),
          .landmarks = landmarks(r.landmarks)};
}

Region from_wire(const wire::BodyRegion& w) {
  const std::string where = "region '" + w.name + "'";
  return {.name = w.name,
          .parent = w.parent,
          .rest_pose = pose(w.rest_pose, where),
          .landmarks = landmarks(w.landmarks, where)};
}

wire::JointDefinition to_wire(const Joint& j, const PatientModel& m) {
  wire::JointDefinition w{.subject = m.subject,
                          .name = j.name,
                          .revision = m.revision,
                          .kind = static_cast<wire::JointKind>(j.kind),
                          .parent_region = j.parent_region,
                          .child_region = j.child_region,
                          .centre = vec(j.centre)};
  for (const auto& c : j.coordinates) {
    w.coordinates.push_back(c.name);
    w.axes.push_back(vec(c.axis));
    w.range_min.push_back(c.range_min);
    w.range_max.push_back(c.range_max);
    w.rest_value.push_back(c.rest_value);
  }
  return w;
}

Joint from_wire(const wire::JointDefinition& w) {
  const std::string where = "joint '" + w.name + "'";
  const size_t n = w.coordinates.size();
  if (w.axes.size() != n || w.range_min.size() != n || w.range_max.size() != n || w.rest_value.size() != n)
    throw ModelError(where + ": coordinate, axis, range and rest-value arrays differ in length");
  Joint j{.name = w.name,
          .kind = cast_enum<wire::JointKind, JointKind>(w.kind, 4, where),
          .parent_region = w.parent_region,
          .child_region = w.child_region,
          .centre = vec(w.centre, where)};
  for (size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d axis = vec(w.axes[i], where);
    if (axis.norm() < 1e-12) throw ModelError(where + ": coordinate " + w.coordinates[i] + " has a zero axis");
    if (!std::isfinite(w.rest_value[i]))
      throw ModelError(where + ": coordinate " + w.coordinates[i] + " has a non-finite rest value");
    j.coordinates.push_back({w.coordinates[i], axis.normalized(), w.range_min[i], w.range_max[i], w.rest_value[i]});
  }
  return j;
}

}  // namespace msk::model
