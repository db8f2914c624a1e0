// Rotations and 4.x frame resolution (PhysicalOffsetFrames and socket paths) of the .osim reader.
#include "osim_internal.hpp"

#include <algorithm>

namespace msk::io::osim {

Eigen::Matrix3d rotation_xyz(const Vec3& angles) {
  return (Eigen::AngleAxisd(angles.x(), Eigen::Vector3d::UnitX()) *
          Eigen::AngleAxisd(angles.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(angles.z(), Eigen::Vector3d::UnitZ()))
      .toRotationMatrix();
}

}  // namespace msk::io::osim

namespace msk::io::osim::detail {

Vec3 euler_xyz(const Eigen::Matrix3d& r) { return r.eulerAngles(0, 1, 2); }

Eigen::Isometry3d make_transform(const Vec3& orientation, const Vec3& translation) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = rotation_xyz(orientation);
  t.translation() = translation;
  return t;
}

bool is_identity(const Eigen::Isometry3d& t) { return t.matrix().isIdentity(0.0); }

std::vector<const XMLElement*> set_objects(const XMLElement* set) {
  std::vector<const XMLElement*> out;
  if (set == nullptr) return out;
  const XMLElement* objects = set->FirstChildElement("objects");
  if (objects == nullptr) return out;
  for (const XMLElement* e = objects->FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) out.push_back(e);
  return out;
}

std::string_view path_leaf(std::string_view path) {
  while (!path.empty() && path.back() == '/') path.remove_suffix(1);
  const auto slash = path.rfind('/');
  return slash == std::string_view::npos ? path : path.substr(slash + 1);
}

OffsetFrame read_offset_frame(const Reader& reader, const XMLElement& e) {
  OffsetFrame f;
  f.name = reader.attribute(e, "name");
  f.socket_parent = Reader::text(reader.require(e, "socket_parent"));
  f.translation = reader.vec3_or(e, "translation", Vec3::Zero());
  f.orientation = reader.vec3_or(e, "orientation", Vec3::Zero());
  f.element = &e;
  return f;
}

bool FrameTable::is_body(std::string_view name) const {
  return std::find(bodies_.begin(), bodies_.end(), name) != bodies_.end();
}

const OffsetFrame* FrameTable::find_frame(std::string_view name, std::string_view joint, std::string_view body) const {
  const auto match = [&](const OffsetFrame& f) { return f.name == name; };
  if (!joint.empty()) {
    for (const auto& f : frames_) {
      if (match(f) && f.owner_joint == joint) return &f;
    }
  }
  if (!body.empty()) {
    for (const auto& f : frames_) {
      if (match(f) && f.owner_body == body) return &f;
    }
  }
  return nullptr;
}

Placement FrameTable::resolve(std::string_view path, std::string_view joint, std::string_view body,
                              const XMLElement& at) const {
  return resolve_depth(path, joint, body, at, 0);
}

namespace {

// The components of a socket path, without empty, "." and ".." components.
std::vector<std::string_view> path_parts(std::string_view path) {
  std::vector<std::string_view> parts;
  for (std::size_t i = 0; i <= path.size();) {
    const auto slash = std::min(path.find('/', i), path.size());
    const auto part = path.substr(i, slash - i);
    if (!part.empty() && part != "." && part != "..") parts.push_back(part);
    i = slash + 1;
  }
  return parts;
}

}  // namespace

FrameTable::Target FrameTable::lookup(const std::vector<std::string_view>& parts, std::string_view joint,
                                      std::string_view body) const {
  const std::string_view leaf = parts.back();
  const std::size_t n = parts.size();
  if (n >= 3 && parts[n - 3] == "jointset") return {find_frame(leaf, parts[n - 2], ""), {}};
  if (n >= 3 && parts[n - 3] == "bodyset") return {find_frame(leaf, "", parts[n - 2]), {}};
  if (n >= 2 && parts[n - 2] == "bodyset") return {nullptr, is_body(leaf) ? std::string(leaf) : std::string()};
  if (const OffsetFrame* frame = find_frame(leaf, joint, body)) return {frame, {}};
  if (is_body(leaf) || leaf == ground_) return {nullptr, std::string(leaf)};
  const auto any = std::find_if(frames_.begin(), frames_.end(), [&](const OffsetFrame& f) { return f.name == leaf; });
  return {any != frames_.end() ? &*any : nullptr, {}};
}

Placement FrameTable::resolve_depth(std::string_view path, std::string_view joint, std::string_view body,
                                    const XMLElement& at, int depth) const {
  const std::string shown(path.substr(0, 200));
  if (depth > 32) reader_.fail(at, "frame chain too long (a cycle?) at '" + shown + "'");
  const std::vector<std::string_view> parts = path_parts(path);
  if (parts.empty()) {
    if (path.find("..") != std::string_view::npos && !body.empty()) return {std::string(body)};
    reader_.fail(at, "frame path '" + shown + "' names no frame");
  }
  const Target target = lookup(parts, joint, body);
  if (!target.body.empty()) return {target.body};
  if (target.frame == nullptr) reader_.fail(at, "unknown frame '" + shown + "'");
  const OffsetFrame& frame = *target.frame;
  Placement parent = resolve_depth(frame.socket_parent, frame.owner_joint, frame.owner_body, *frame.element, depth + 1);
  const bool direct = is_identity(parent.in_body);
  parent.in_body = parent.in_body * make_transform(frame.orientation, frame.translation);
  parent.orientation = direct ? frame.orientation : euler_xyz(parent.in_body.linear());
  parent.translation = direct ? frame.translation : Vec3(parent.in_body.translation());
  return parent;
}

}  // namespace msk::io::osim::detail
