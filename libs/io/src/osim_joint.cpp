// Joints of the .osim reader: coordinates, CustomJoint spatial transforms, 3.x nested joints
// and 4.x JointSet joints with their PhysicalOffsetFrames.
#include "osim_internal.hpp"

#include <algorithm>

namespace msk::io::osim::detail {

namespace {

constexpr std::array<std::string_view, 6> kAxisNames{"rotation1",    "rotation2",    "rotation3",
                                                      "translation1", "translation2", "translation3"};

MotionType parse_motion_type(const Reader& reader, const XMLElement& e) {
  const std::string t = Reader::text(e);
  if (t == "rotational") return MotionType::rotational;
  if (t == "translational") return MotionType::translational;
  if (t == "coupled") return MotionType::coupled;
  reader.fail(e, "unknown motion type '" + t.substr(0, 40) + "'");
}

Coordinate read_coordinate(const Reader& reader, const XMLElement& e, bool& typed) {
  Coordinate c;
  c.name = reader.attribute(e, "name");
  const XMLElement* type = Reader::child(e, "motion_type");
  typed = type != nullptr;
  if (typed) c.motion_type = parse_motion_type(reader, *type);
  c.default_value = reader.number_or(e, "default_value", 0.0);
  if (const XMLElement* range = Reader::child(e, "range")) {
    const auto r = reader.numbers(*range, 2);
    if (r[0] > r[1]) reader.fail(*range, "minimum exceeds maximum");
    c.range = {r[0], r[1]};
  }
  c.clamped = reader.boolean_or(e, "clamped", false);
  c.locked = reader.boolean_or(e, "locked", false);
  c.prescribed = reader.boolean_or(e, "prescribed", false);
  return c;
}

std::vector<Coordinate> read_coordinate_list(const Reader& reader, const XMLElement& joint, std::vector<bool>& typed) {
  std::vector<const XMLElement*> elements;
  if (const XMLElement* list = Reader::child(joint, "coordinates")) {
    for (const XMLElement* c = list->FirstChildElement("Coordinate"); c != nullptr; c = c->NextSiblingElement("Coordinate")) {
      elements.push_back(c);
    }
  } else {
    elements = set_objects(Reader::child(joint, "CoordinateSet"));
  }
  std::vector<Coordinate> out;
  for (const XMLElement* c : elements) {
    if (std::string_view(c->Name()) != "Coordinate") continue;
    bool has_type = false;
    out.push_back(read_coordinate(reader, *c, has_type));
    typed.push_back(has_type);
  }
  return out;
}

MotionType derived_type(const Joint& joint, std::size_t index) {
  const std::string& name = joint.coordinates[index].name;
  if (joint.type == "CustomJoint") {
    const auto drives = [&](std::size_t axis) {
      const auto& names = joint.spatial_transform[axis].coordinates;
      return std::find(names.begin(), names.end(), name) != names.end();
    };
    if (drives(0) || drives(1) || drives(2)) return MotionType::rotational;
    if (drives(3) || drives(4) || drives(5)) return MotionType::translational;
    return MotionType::rotational;
  }
  if (joint.type == "SliderJoint") return MotionType::translational;
  if (joint.type == "FreeJoint") return index < 3 ? MotionType::rotational : MotionType::translational;
  if (joint.type == "PlanarJoint") return index < 1 ? MotionType::rotational : MotionType::translational;
  return MotionType::rotational;
}

void finish_joint(const Reader& reader, const XMLElement& e, Joint& j, const std::vector<bool>& typed) {
  if (j.type == "CustomJoint") j.spatial_transform = read_spatial_transform(reader, e);
  for (std::size_t i = 0; i < j.coordinates.size(); ++i) {
    if (!typed[i]) j.coordinates[i].motion_type = derived_type(j, i);
  }
  for (const auto& axis : j.spatial_transform) {
    for (const auto& name : axis.coordinates) {
      const bool known = std::any_of(j.coordinates.begin(), j.coordinates.end(),
                                     [&](const Coordinate& c) { return c.name == name; });
      if (!known) reader.fail(e, "transform axis names coordinate '" + name + "' the joint does not have");
    }
  }
  if (j.parent_body == j.child_body) reader.fail(e, "joint connects body '" + j.child_body + "' to itself");
}

}  // namespace

std::array<TransformAxis, 6> read_spatial_transform(const Reader& reader, const XMLElement& joint) {
  const XMLElement& st = reader.require(joint, "SpatialTransform");
  std::array<TransformAxis, 6> axes{};
  std::array<bool, 6> seen{};
  for (const XMLElement* a = st.FirstChildElement("TransformAxis"); a != nullptr; a = a->NextSiblingElement("TransformAxis")) {
    const std::string name = reader.attribute(*a, "name");
    const auto it = std::find(kAxisNames.begin(), kAxisNames.end(), name);
    if (it == kAxisNames.end()) reader.fail(*a, "unknown transform axis name");
    const auto k = static_cast<std::size_t>(it - kAxisNames.begin());
    if (seen[k]) reader.fail(*a, "transform axis given twice");
    seen[k] = true;
    TransformAxis& axis = axes[k];
    if (const XMLElement* coords = Reader::child(*a, "coordinates")) {
      const std::string names = Reader::text(*coords);
      for (const auto word : model_xml::split_words(names)) axis.coordinates.emplace_back(word);
    }
    const XMLElement& dir = reader.require(*a, "axis");
    axis.axis = reader.vec3(dir);
    if (axis.axis.norm() == 0.0) reader.fail(dir, "zero axis");
    auto function = find_function(reader, *a, "function");
    if (!function) reader.fail(*a, "missing function");
    axis.function = std::move(*function);
  }
  for (std::size_t k = 0; k < seen.size(); ++k) {
    if (!seen[k]) reader.fail(st, "missing <TransformAxis name=\"" + std::string(kAxisNames[k]) + "\">");
  }
  return axes;
}

Joint read_joint_3x(const Reader& reader, const XMLElement& e, const std::string& child) {
  Joint j;
  j.name = reader.attribute(e, "name");
  j.type = e.Name();
  j.child_body = child;
  const XMLElement& parent = reader.require(e, "parent_body");
  j.parent_body = Reader::text(parent);
  if (j.parent_body.empty()) reader.fail(parent, "empty parent body");
  j.location_in_parent = reader.vec3_or(e, "location_in_parent", Vec3::Zero());
  j.orientation_in_parent = reader.vec3_or(e, "orientation_in_parent", Vec3::Zero());
  j.location_in_child = reader.vec3_or(e, "location", Vec3::Zero());
  j.orientation_in_child = reader.vec3_or(e, "orientation", Vec3::Zero());
  j.reverse = reader.boolean_or(e, "reverse", false);
  std::vector<bool> typed;
  j.coordinates = read_coordinate_list(reader, e, typed);
  finish_joint(reader, e, j, typed);
  return j;
}

Joint read_joint_4x(const Reader& reader, const XMLElement& e, FrameTable& frames) {
  Joint j;
  j.name = reader.attribute(e, "name");
  j.type = e.Name();
  if (const XMLElement* list = Reader::child(e, "frames")) {
    for (const XMLElement* f = list->FirstChildElement(); f != nullptr; f = f->NextSiblingElement()) {
      OffsetFrame frame = read_offset_frame(reader, *f);
      frame.owner_joint = j.name;
      frames.add(std::move(frame));
    }
  }
  const XMLElement& parent_socket = reader.require(e, "socket_parent_frame");
  const XMLElement& child_socket = reader.require(e, "socket_child_frame");
  const Placement parent = frames.resolve(Reader::text(parent_socket), j.name, "", parent_socket);
  const Placement child = frames.resolve(Reader::text(child_socket), j.name, "", child_socket);
  j.parent_body = parent.body;
  j.location_in_parent = parent.translation;
  j.orientation_in_parent = parent.orientation;
  j.child_body = child.body;
  j.location_in_child = child.translation;
  j.orientation_in_child = child.orientation;
  j.reverse = reader.boolean_or(e, "reverse", false);
  std::vector<bool> typed;
  j.coordinates = read_coordinate_list(reader, e, typed);
  finish_joint(reader, e, j, typed);
  return j;
}

}  // namespace msk::io::osim::detail
