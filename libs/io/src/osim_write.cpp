// The .osim writer (OpenSim 4.x layout): document, ground, bodies, joints.
#include "file_write.hpp"
#include "osim_write_internal.hpp"

#include <array>
#include <charconv>
#include <fstream>
#include <stdexcept>

namespace msk::io {

namespace {

using osim::Vec3;
using osim::detail::XmlOut;

constexpr std::array<const char*, 6> kAxisNames{"rotation1",    "rotation2",    "rotation3",
                                                "translation1", "translation2", "translation3"};

bool has_offset(const osim::Mesh& m) { return !m.orientation.isZero(0.0) || !m.translation.isZero(0.0); }

void write_mesh(XmlOut& out, const osim::Mesh& m) {
  out.open("Mesh", m.name);
  out.leaf("socket_frame", std::string(".."));
  out.leaf("scale_factors", m.scale_factors);
  out.leaf("mesh_file", m.mesh_file);
  out.close();
}

void write_wrap_object(XmlOut& out, const osim::WrapObject& w) {
  static constexpr std::array<const char*, 4> kClass{"WrapSphere", "WrapCylinder", "WrapEllipsoid", "WrapTorus"};
  out.open(kClass[static_cast<std::size_t>(w.type)], w.name);
  out.leaf("xyz_body_rotation", w.xyz_body_rotation);
  out.leaf("translation", w.translation);
  out.leaf("active", w.active);
  out.leaf("quadrant", w.quadrant);
  switch (w.type) {
    case osim::WrapObjectType::wrap_sphere:
      out.leaf("radius", w.radius);
      break;
    case osim::WrapObjectType::wrap_cylinder:
      out.leaf("radius", w.radius);
      out.leaf("length", w.length);
      break;
    case osim::WrapObjectType::wrap_ellipsoid:
      out.leaf("dimensions", w.dimensions);
      break;
    case osim::WrapObjectType::wrap_torus:
      out.leaf("inner_radius", w.inner_radius);
      out.leaf("outer_radius", w.outer_radius);
      break;
  }
  out.close();
}

// Meshes, offset meshes (each in a PhysicalOffsetFrame of <components>) and wrap objects.
void write_body_parts(XmlOut& out, const osim::Model& model, const osim::Body& b) {
  out.open("attached_geometry");
  for (const auto& m : b.attached_geometry) {
    if (!has_offset(m)) write_mesh(out, m);
  }
  out.close();
  out.open("components");
  for (const auto& m : b.attached_geometry) {
    if (!has_offset(m)) continue;
    out.open("PhysicalOffsetFrame", m.name + "_frame");
    out.open("attached_geometry");
    write_mesh(out, m);
    out.close();
    out.leaf("socket_parent", osim::detail::body_path(model, b.name));
    out.leaf("translation", m.translation);
    out.leaf("orientation", m.orientation);
    out.close();
  }
  out.close();
  out.open("WrapObjectSet", std::string("wrapobjectset"));
  out.open("objects");
  for (const auto& w : b.wrap_objects) write_wrap_object(out, w);
  out.close();
  out.open("groups");
  out.close();
  out.close();
}

void write_body(XmlOut& out, const osim::Model& model, const osim::Body& b) {
  out.open("Body", b.name);
  write_body_parts(out, model, b);
  out.leaf("mass", b.mass);
  out.leaf("mass_center", b.mass_center);
  out.leaf("inertia", std::vector<double>(b.inertia.begin(), b.inertia.end()));
  out.close();
}

void write_coordinate(XmlOut& out, const osim::Coordinate& c) {
  out.open("Coordinate", c.name);
  out.leaf("default_value", c.default_value);
  out.leaf("default_speed_value", 0.0);
  out.leaf("range", std::vector<double>{c.range[0], c.range[1]});
  out.leaf("clamped", c.clamped);
  out.leaf("locked", c.locked);
  out.leaf("prescribed", c.prescribed);
  out.close();
}

void write_frame(XmlOut& out, const osim::Model& model, const std::string& name, const std::string& body,
                 const Vec3& translation, const Vec3& orientation) {
  out.open("PhysicalOffsetFrame", name);
  out.leaf("socket_parent", osim::detail::body_path(model, body));
  out.leaf("translation", translation);
  out.leaf("orientation", orientation);
  out.close();
}

void write_joint(XmlOut& out, const osim::Model& model, const osim::Joint& j) {
  const std::string parent_frame = j.parent_body + "_offset";
  const std::string child_frame = j.child_body + "_offset";
  out.open(j.type.c_str(), j.name);
  out.leaf("socket_parent_frame", parent_frame);
  out.leaf("socket_child_frame", child_frame);
  out.open("coordinates");
  for (const auto& c : j.coordinates) write_coordinate(out, c);
  out.close();
  out.open("frames");
  write_frame(out, model, parent_frame, j.parent_body, j.location_in_parent, j.orientation_in_parent);
  write_frame(out, model, child_frame, j.child_body, j.location_in_child, j.orientation_in_child);
  out.close();
  if (j.type == "CustomJoint") {
    out.open("SpatialTransform");
    for (std::size_t k = 0; k < kAxisNames.size(); ++k) {
      const auto& axis = j.spatial_transform[k];
      out.open("TransformAxis", std::string(kAxisNames[k]));
      std::string names;
      for (const auto& c : axis.coordinates) names += (names.empty() ? "" : " ") + c;
      out.leaf("coordinates", names);
      out.leaf("axis", axis.axis);
      osim::detail::write_function(out, axis.function, "function");
      out.close();
    }
    out.close();
  }
  out.close();
}

template <typename Items, typename Write>
void write_set(XmlOut& out, const char* tag, const char* name, const Items& items, Write write) {
  out.open(tag, std::string(name));
  out.open("objects");
  for (const auto& item : items) write(item);
  out.close();
  out.open("groups");
  out.close();
  out.close();
}

}  // namespace

std::string format_osim(const OsimModel& model, const OsimWriteOptions& options) {
  osim::detail::check_writable(model);
  XmlOut out;
  out.declaration("xml version=\"1.0\" encoding=\"UTF-8\" ");
  out.open("OpenSimDocument");
  out.attribute("Version", "40000");
  out.open("Model", model.name);
  out.open("Ground", model.ground.name);
  write_body_parts(out, model, model.ground);
  out.close();
  out.leaf("gravity", model.gravity);
  out.leaf("credits", model.credits);
  out.leaf("publications", model.publications);
  out.leaf("length_units", std::string("meters"));
  out.leaf("force_units", std::string("N"));
  write_set(out, "BodySet", "bodyset", model.bodies, [&](const osim::Body& b) { write_body(out, model, b); });
  write_set(out, "JointSet", "jointset", model.joints, [&](const osim::Joint& j) { write_joint(out, model, j); });
  write_set(out, "ConstraintSet", "constraintset", model.constraints,
            [&](const osim::Constraint& c) { osim::detail::write_coupler(out, c); });
  osim::detail::write_forces(out, model, options);
  osim::detail::write_markers(out, model);
  out.close();
  out.close();
  return out.str();
}

void write_osim(const std::filesystem::path& path, const OsimModel& model, const OsimWriteOptions& options) {
  const std::string text = format_osim(model, options);
  detail::write_file(path, text);
}

}  // namespace msk::io
