// A patient model from an OpenSim model at one pose (see atlas/osim_patient.hpp).
#include <atlas/osim_patient.hpp>

#include "osim_patient_internal.hpp"
#include "osim_source.hpp"

#include <io/mesh_file.hpp>
#include <io/osim.hpp>
#include <model/errors.hpp>

#include <Eigen/Geometry>

#include <cmath>
#include <set>
#include <sstream>

namespace msk::atlas {

using model::ModelError;
using Vec3 = Eigen::Vector3d;

namespace {

std::string number(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

// The slope (+1 or -1) when `f` is a LinearFunction k q + c with |k| = 1, else 0.
double unit_slope(const io::osim::Function& f) {
  if (f.type != io::osim::FunctionType::linear_function || f.coefficients.size() != 2) return 0.0;
  const double k = f.coefficients[0] * f.scale;
  return (k == 1.0 || k == -1.0) ? k : 0.0;
}

bool is_constant(const io::osim::Function& f) {
  return f.type == io::osim::FunctionType::constant ||
         (f.type == io::osim::FunctionType::polynomial_function && f.coefficients.size() <= 1);
}

model::JointKind kind_of(bool from_ground, bool moves, size_t rotations) {
  if (from_ground && moves) return model::JointKind::free;
  if (rotations == 0) return model::JointKind::weld;
  return rotations == 1 ? model::JointKind::hinge : model::JointKind::ball;
}

// Joint `j` as a model joint at the pose: see the header for what is frozen.
model::Joint joint_of(const io::OsimModel& osim, const io::osim::Joint& j,
                      const std::map<std::string, model::Pose>& poses, const std::map<std::string, double>& values,
                      std::vector<std::string>& warnings) {
  const std::string where = "osim joint '" + j.name + "'";
  const bool from_ground = j.parent_body == osim.ground.name;
  const model::Pose in_parent =
      poses.at(j.parent_body) * detail::joint_frame(j.location_in_parent, j.orientation_in_parent);
  const model::Pose in_child =
      poses.at(j.child_body) * detail::joint_frame(j.location_in_child, j.orientation_in_child);
  model::Joint out{.name = j.name,
                   .parent_region = from_ground ? std::string() : j.parent_body,
                   .child_region = j.child_body,
                   .centre = in_child.translation};
  // R_ground_F * R1 * R2 * R3: constant (and frozen) rotations are moved to the right past the
  // coordinate rotations, P R(a, q) = R(P a, q) P, so each coordinate axis is P a in ground.
  Eigen::Matrix3d p = in_parent.rotation.toRotationMatrix();
  for (const auto& axis : detail::joint_axes(j)) {
    const double v = detail::axis_value(axis, values, j.name);
    const bool driven = !axis.coordinate.empty() && !is_constant(axis.function);
    if (!axis.rotation) {
      if (driven)
        warnings.push_back(where + ": translation along (" + number(axis.direction.x()) + ", " +
                           number(axis.direction.y()) + ", " + number(axis.direction.z()) + ") driven by '" +
                           axis.coordinate + "' frozen at " + number(v) + " m");
      continue;
    }
    const double k = driven ? unit_slope(axis.function) : 0.0;
    if (k == 0.0) {
      if (driven)
        warnings.push_back(where + ": rotation driven by '" + axis.coordinate + "' through a " +
                           "function other than ±q + c, frozen at " + number(v) + " rad");
      p = p * Eigen::AngleAxisd(v, axis.direction).toRotationMatrix();
      continue;
    }
    // R(a, k q + c) = R(k a, q) R(a, c).
    const double q = values.at(axis.coordinate);
    const io::osim::Coordinate* c = osim.find_coordinate(axis.coordinate);
    if (c == nullptr) throw ModelError(where + ": no coordinate named '" + axis.coordinate + "'");
    out.coordinates.push_back({.name = c->name,
                               .axis = p * (k * axis.direction),
                               .range_min = c->range[0],
                               .range_max = c->range[1],
                               .rest_value = q});
    p = p * Eigen::AngleAxisd(v - k * q, axis.direction).toRotationMatrix();
  }
  out.kind = kind_of(from_ground, !j.coordinates.empty(), out.coordinates.size());
  return out;
}

std::filesystem::path find_mesh_file(const std::string& file, const std::filesystem::path& osim_dir,
                                     const std::filesystem::path& geometry_dir) {
  const std::filesystem::path f(file);
  if (f.is_absolute()) return f;
  if (!geometry_dir.empty()) return geometry_dir / f;
  for (const auto& dir : {osim_dir / "geometry", osim_dir / "Geometry", osim_dir})
    if (std::filesystem::exists(dir / f)) return dir / f;
  return osim_dir / "geometry" / f;
}

// The body's meshes as bone parts in the model frame; failures become warnings.
void add_meshes(const io::osim::Body& body, const model::Pose& body_pose, const std::filesystem::path& osim_dir,
                const OsimPatientOptions& options, model::PatientModel& m, std::set<std::string>& names,
                std::vector<std::string>& warnings) {
  for (const auto& mesh : body.attached_geometry) {
    const auto path = find_mesh_file(mesh.mesh_file, osim_dir, options.geometry_dir);
    io::PolyData data;
    try {
      data = io::read_mesh(path);
    } catch (const std::exception& e) {
      warnings.push_back("osim body '" + body.name + "': mesh '" + mesh.mesh_file + "' skipped: " + e.what());
      continue;
    }
    if (data.mesh.triangle_count() == 0) {
      warnings.push_back("osim body '" + body.name + "': mesh '" + path.string() + "' skipped: no triangles");
      continue;
    }
    const model::Pose placement =
        body_pose *
        model::Pose{Eigen::Quaterniond(io::osim::rotation_xyz(mesh.orientation)).normalized(), mesh.translation};
    auto& v = data.mesh.vertices;
    for (Eigen::Index i = 0; i < v.rows(); ++i) {
      const Vec3 local = v.row(i).transpose().cwiseProduct(mesh.scale_factors);
      v.row(i) = (placement * local).transpose();
    }
    // A mirroring scale turns the triangles inside out: keep them counter-clockwise from outside.
    if (mesh.scale_factors.prod() < 0) data.mesh.triangles.col(1).swap(data.mesh.triangles.col(2));
    std::string name =
        mesh.name.empty() ? body.name + "_" + std::filesystem::path(mesh.mesh_file).stem().string() : mesh.name;
    for (int k = 2; names.count(name) > 0; ++k)
      name = (mesh.name.empty() ? body.name : mesh.name) + "_" + std::to_string(k);
    names.insert(name);
    m.meshes.push_back(
        {.name = name, .kind = model::PartKind::bone, .region = body.name, .mesh = std::move(data.mesh)});
  }
}

}  // namespace

OsimPatient osim_patient(const io::OsimModel& osim, const std::filesystem::path& source,
                         const OsimPatientOptions& options) {
  const auto values = osim_coordinate_values(osim, options.pose);
  const auto poses = osim_body_poses(osim, values);
  OsimPatient out;
  model::PatientModel& m = out.model;
  m.subject = !options.subject.empty() ? options.subject : !osim.name.empty() ? osim.name : source.stem().string();
  m.source = source.string();
  const detail::OsimFrames frames(poses);
  for (const auto& body : osim.bodies) {
    const io::osim::Joint* j = osim.joint_of_child(body.name);  // osim_body_poses found one
    model::Region region{.name = body.name,
                         .parent = j->parent_body == osim.ground.name ? std::string() : j->parent_body,
                         .rest_pose = poses.at(body.name),
                         .landmarks = detail::osim_markers(osim, frames, body.name)};
    for (auto& l : region.landmarks) l.motion_landmark = true;
    m.regions.push_back(std::move(region));
  }
  for (const auto& marker : osim.markers)
    if (marker.body == osim.ground.name)
      out.warnings.push_back("osim marker '" + marker.name + "' is fixed to the ground: no region holds it");
  for (const auto& j : osim.joints) {
    if (j.child_body == osim.ground.name) throw ModelError("osim joint '" + j.name + "': the ground is its child");
    m.joints.push_back(joint_of(osim, j, poses, values, out.warnings));
  }
  if (options.muscles) m.muscles = detail::osim_line_muscles(osim, frames, values, out.warnings);
  if (options.load_meshes) {
    std::set<std::string> names;
    for (const auto& body : osim.bodies)
      add_meshes(body, poses.at(body.name), source.parent_path(), options, m, names, out.warnings);
  }
  return out;
}

OsimPatient read_osim_patient(const std::filesystem::path& osim, const OsimPatientOptions& options) {
  return osim_patient(io::read_osim(osim), osim, options);
}

model::PatientModel patient_model_from_osim(const std::filesystem::path& osim, const OsimPatientOptions& options) {
  return read_osim_patient(osim, options).model;
}

}  // namespace msk::atlas
