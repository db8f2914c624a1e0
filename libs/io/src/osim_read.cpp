// The .osim reader's entry points: document, version and layout (3.x nested joints or 4.x
// JointSet with socket paths), then bodies, joints, markers and muscles.
#include <io/osim.hpp>

#include "osim_internal.hpp"

#include <charconv>
#include <set>
#include <system_error>

namespace msk::io {

namespace {

using osim::detail::Placement;
using osim::detail::Reader;
using tinyxml2::XMLElement;

// Records `name` in `seen`; throws ParseError at `at` when it was there already.
void unique(const Reader& reader, std::set<std::string>& seen, const std::string& name, const XMLElement& at,
            const char* what) {
  if (!seen.insert(name).second) reader.fail(at, std::string("duplicate ") + what + " name '" + name + "'");
}

void check_coordinates(const Reader& reader, const osim::Model& m, const XMLElement& at) {
  std::set<std::string> seen;
  for (const auto& j : m.joints) {
    for (const auto& c : j.coordinates) unique(reader, seen, c.name, at, "coordinate");
  }
}

void read_markers_and_forces(const Reader& reader, const XMLElement& model, osim::Model& m,
                             const osim::detail::AttachmentResolver& attach) {
  const auto coordinate = [&](const XMLElement& at, const std::string& reference) {
    const std::string name(osim::detail::path_leaf(reference));
    if (m.find_coordinate(name) == nullptr) reader.fail(at, "unknown coordinate '" + reference.substr(0, 200) + "'");
    return name;
  };
  if (const XMLElement* forces = Reader::child(model, "ForceSet")) {
    m.muscles = osim::detail::read_muscles(reader, *forces, m, attach, coordinate);
    std::set<std::string> seen;
    for (const auto& muscle : m.muscles) unique(reader, seen, muscle.name, *forces, "muscle");
  }
  if (const XMLElement* markers = Reader::child(model, "MarkerSet")) {
    m.markers = osim::detail::read_markers(reader, *markers, attach);
    std::set<std::string> seen;
    for (const auto& marker : m.markers) unique(reader, seen, marker.name, *markers, "marker");
  }
}

void read_3x(const Reader& reader, const XMLElement& model, osim::Model& m) {
  const XMLElement& body_set = reader.require(model, "BodySet");
  std::vector<std::pair<const XMLElement*, std::string>> joints;
  std::set<std::string> names;
  bool has_ground = false;
  for (const XMLElement* b : osim::detail::set_objects(&body_set)) {
    if (std::string_view(b->Name()) != "Body") continue;
    osim::Body body;
    body.name = reader.attribute(*b, "name");
    unique(reader, names, body.name, *b, "body");
    const XMLElement* wrapper = Reader::child(*b, "Joint");
    const XMLElement* joint = wrapper != nullptr ? wrapper->FirstChildElement() : nullptr;
    if (joint != nullptr) osim::detail::read_body_inertial(reader, *b, body);
    body.attached_geometry = osim::detail::read_meshes_3x(reader, *b, body.name);
    body.wrap_objects = osim::detail::read_wrap_objects(reader, *b);
    if (joint == nullptr) {
      if (has_ground) reader.fail(*b, "a second body without a joint (only the ground has none)");
      has_ground = true;
      m.ground = std::move(body);
      continue;
    }
    joints.emplace_back(joint, body.name);
    m.bodies.push_back(std::move(body));
  }
  std::set<std::string> joint_names;
  for (const auto& [e, child] : joints) {
    osim::Joint j = osim::detail::read_joint_3x(reader, *e, child);
    if (m.find_body(j.parent_body) == nullptr) reader.fail(*e, "unknown parent body '" + j.parent_body + "'");
    unique(reader, joint_names, j.name, *e, "joint");
    m.joints.push_back(std::move(j));
  }
  check_coordinates(reader, m, body_set);
  read_markers_and_forces(reader, model, m, [&](const XMLElement& e) {
    const XMLElement& b = reader.require(e, "body");
    const std::string name = Reader::text(b);
    if (m.find_body(name) == nullptr) reader.fail(b, "unknown body '" + name.substr(0, 200) + "'");
    return Placement{name};
  });
}

void read_4x(const Reader& reader, const XMLElement& model, osim::Model& m) {
  const XMLElement* ground = Reader::child(model, "Ground");
  if (ground != nullptr && ground->Attribute("name") != nullptr) m.ground.name = ground->Attribute("name");
  std::vector<std::pair<const XMLElement*, std::size_t>> body_elements;
  std::set<std::string> names{m.ground.name};
  std::vector<std::string> body_names;
  if (const XMLElement* body_set = Reader::child(model, "BodySet")) {
    for (const XMLElement* b : osim::detail::set_objects(body_set)) {
      if (std::string_view(b->Name()) != "Body") continue;
      osim::Body body;
      body.name = reader.attribute(*b, "name");
      unique(reader, names, body.name, *b, "body");
      osim::detail::read_body_inertial(reader, *b, body);
      body.wrap_objects = osim::detail::read_wrap_objects(reader, *b);
      body_elements.emplace_back(b, m.bodies.size());
      body_names.push_back(body.name);
      m.bodies.push_back(std::move(body));
    }
  }
  if (ground != nullptr) m.ground.wrap_objects = osim::detail::read_wrap_objects(reader, *ground);
  osim::detail::FrameTable frames(reader, m.ground.name, body_names);
  // Meshes: those of the ground and bodies, then those of PhysicalOffsetFrames in <components>.
  std::vector<std::pair<const XMLElement*, osim::Body*>> owners;
  if (ground != nullptr) owners.emplace_back(ground, &m.ground);
  for (const auto& [b, index] : body_elements) owners.emplace_back(b, &m.bodies[index]);
  std::vector<osim::detail::OffsetFrame> component_frames;
  for (const auto& [e, body] : owners) {
    const XMLElement* components = Reader::child(*e, "components");
    for (const XMLElement* f = components != nullptr ? components->FirstChildElement("PhysicalOffsetFrame") : nullptr;
         f != nullptr; f = f->NextSiblingElement("PhysicalOffsetFrame")) {
      osim::detail::OffsetFrame frame = osim::detail::read_offset_frame(reader, *f);
      frame.owner_body = body->name;
      frames.add(frame);
      component_frames.push_back(std::move(frame));
    }
    osim::detail::read_meshes_4x(reader, *e, body->name, {body->name}, body->attached_geometry);
  }
  for (const auto& f : component_frames) {
    const Placement at = frames.resolve(f.name, "", f.owner_body, *f.element);
    osim::Body* body = at.body == m.ground.name ? &m.ground : nullptr;
    for (auto& candidate : m.bodies) body = candidate.name == at.body ? &candidate : body;
    osim::detail::read_meshes_4x(reader, *f.element, f.name, at, body->attached_geometry);
  }
  std::set<std::string> joint_names;
  for (const XMLElement* e : osim::detail::set_objects(Reader::child(model, "JointSet"))) {
    osim::Joint j = osim::detail::read_joint_4x(reader, *e, frames);
    unique(reader, joint_names, j.name, *e, "joint");
    m.joints.push_back(std::move(j));
  }
  check_coordinates(reader, m, model);
  read_markers_and_forces(reader, model, m, [&](const XMLElement& e) {
    if (const XMLElement* socket = Reader::child(e, "socket_parent_frame")) {
      return frames.resolve(Reader::text(*socket), "", "", *socket);
    }
    const XMLElement& b = reader.require(e, "body");  // 3.x spelling inside a 4.x layout
    return frames.resolve(Reader::text(b), "", "", b);
  });
}

}  // namespace

OsimModel parse_osim(std::span<const std::byte> bytes, const std::string& name) {
  const Reader reader(name);
  const std::string text = model_xml::to_utf8_text(bytes, name);
  tinyxml2::XMLDocument doc;
  reader.parse(doc, text);
  const XMLElement* root = doc.RootElement();
  const XMLElement* model = root;
  int version = 0;
  if (std::string_view(root->Name()) == "OpenSimDocument") {
    if (const char* v = root->Attribute("Version")) {
      const std::string_view text(v);
      const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), version);
      if (ec != std::errc() || end != text.data() + text.size() || version <= 0) {
        reader.fail(*root, "Version is not a positive integer: '" + std::string(text.substr(0, 40)) + "'");
      }
    }
    model = &reader.require(*root, "Model");
  } else if (std::string_view(root->Name()) != "Model") {
    reader.fail(*root, "not an OpenSim document (expected <OpenSimDocument>)");
  }
  osim::Model m;
  m.name = model->Attribute("name") != nullptr ? model->Attribute("name") : "";
  // 4.x: Version 40000 on, or the JointSet / Ground of the 4.0 pre-releases (Version 305xx).
  const bool layout_4x =
      version >= 40000 || Reader::child(*model, "JointSet") != nullptr || Reader::child(*model, "Ground") != nullptr;
  m.document_version = version != 0 ? version : (layout_4x ? 40000 : 30000);
  m.credits = Reader::text_or(*model, "credits", "");
  m.publications = Reader::text_or(*model, "publications", "");
  m.gravity = reader.vec3_or(*model, "gravity", m.gravity);
  if (layout_4x) {
    read_4x(reader, *model, m);
  } else {
    read_3x(reader, *model, m);
  }
  m.constraints = osim::detail::read_constraints(reader, *model);
  return m;
}

OsimModel read_osim(const std::filesystem::path& path) {
  const auto bytes = model_xml::read_file(path);
  return parse_osim(bytes, path.string());
}

}  // namespace msk::io
