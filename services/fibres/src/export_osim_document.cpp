// An OpenSim document (3.x or 4.x) extended with fibre path actuators: read with tinyxml2,
// the actuators appended to its ForceSet, written back (see fibres/export.hpp).
#include "osim_export.hpp"

#include <io/error.hpp>

#include <tinyxml2.h>

#include <algorithm>
#include <set>
#include <stdexcept>
#include <string_view>

namespace msk::fibres::detail {

namespace {

using tinyxml2::XMLDocument;
using tinyxml2::XMLElement;

// The document's layout: its Model element, Version, and the names of its bodies (the ground's
// too: a 3.x ground Body, the 4.x Ground).
struct Document {
  XMLElement* model = nullptr;
  bool v4 = false;
  std::string ground;  ///< 4.x: the Ground's name
  std::set<std::string> bodies;
};

[[noreturn]] void not_opensim(const std::filesystem::path& base, const XMLElement& at, const std::string& reason) {
  throw io::ParseError(base.string(), io::Position::line, static_cast<uint64_t>(at.GetLineNum()), reason);
}

void load(XMLDocument& doc, const std::filesystem::path& base) {
  const tinyxml2::XMLError e = doc.LoadFile(base.string().c_str());
  if (e == tinyxml2::XML_SUCCESS) return;
  if (e == tinyxml2::XML_ERROR_FILE_NOT_FOUND || e == tinyxml2::XML_ERROR_FILE_COULD_NOT_BE_OPENED ||
      e == tinyxml2::XML_ERROR_FILE_READ_ERROR)
    throw io::IoError("write_fibres_osim: cannot read the base document '" + base.string() + "': " + doc.ErrorStr());
  throw io::ParseError(base.string(), io::Position::line, static_cast<uint64_t>(std::max(doc.ErrorLineNum(), 1)),
                       std::string("malformed XML: ") + doc.ErrorStr());
}

Document layout(XMLDocument& doc, const std::filesystem::path& base) {
  XMLElement* root = doc.RootElement();
  if (root == nullptr) throw io::ParseError(base.string(), io::Position::line, 1, "no root element");
  if (std::string_view(root->Name()) != "OpenSimDocument") not_opensim(base, *root, "root is not OpenSimDocument");
  int version = 0;
  if (root->QueryIntAttribute("Version", &version) != tinyxml2::XML_SUCCESS)
    not_opensim(base, *root, "OpenSimDocument has no integer Version");
  Document d{.model = root->FirstChildElement("Model"), .v4 = version >= 40000};
  if (d.model == nullptr) not_opensim(base, *root, "OpenSimDocument has no Model");
  if (const XMLElement* ground = d.model->FirstChildElement("Ground"); ground != nullptr) {
    d.ground = ground->Attribute("name") != nullptr ? ground->Attribute("name") : "ground";
    d.bodies.insert(d.ground);
  }
  const XMLElement* set = d.model->FirstChildElement("BodySet");
  const XMLElement* objects = set != nullptr ? set->FirstChildElement("objects") : nullptr;
  for (const XMLElement* b = objects != nullptr ? objects->FirstChildElement("Body") : nullptr; b != nullptr;
       b = b->NextSiblingElement("Body"))
    if (b->Attribute("name") != nullptr) d.bodies.insert(b->Attribute("name"));
  return d;
}

// The first child `tag` of `parent`, appended when there is none.
XMLElement* child(XMLDocument& doc, XMLElement& parent, const char* tag) {
  XMLElement* c = parent.FirstChildElement(tag);
  return c != nullptr ? c : parent.InsertEndChild(doc.NewElement(tag))->ToElement();
}

void leaf(XMLDocument& doc, XMLElement& parent, const char* tag, const std::string& text) {
  XMLElement* e = doc.NewElement(tag);
  e->SetText(text.c_str());
  parent.InsertEndChild(e);
}

std::string vector_text(const Eigen::Vector3d& v) {
  return exact_number(v.x()) + " " + exact_number(v.y()) + " " + exact_number(v.z());
}

XMLElement* path_point(XMLDocument& doc, const io::osim::PathPoint& p, const Document& d) {
  XMLElement* e = doc.NewElement("PathPoint");
  e->SetAttribute("name", p.name.c_str());
  if (d.v4) {
    leaf(doc, *e, "socket_parent_frame", (p.body == d.ground ? "/" : "/bodyset/") + p.body);
    leaf(doc, *e, "location", vector_text(p.location));
  } else {
    leaf(doc, *e, "location", vector_text(p.location));
    leaf(doc, *e, "body", p.body);
  }
  return e;
}

XMLElement* actuator(XMLDocument& doc, const io::osim::Muscle& m, const Document& d) {
  XMLElement* e = doc.NewElement("PathActuator");
  e->SetAttribute("name", m.name.c_str());
  XMLElement* path = child(doc, *e, "GeometryPath");
  if (d.v4) path->SetAttribute("name", "geometrypath");
  XMLElement* set = child(doc, *path, "PathPointSet");
  XMLElement* objects = child(doc, *set, "objects");
  for (const auto& p : m.path_points) objects->InsertEndChild(path_point(doc, p, d));
  child(doc, *set, "groups");
  leaf(doc, *e, "optimal_force", exact_number(m.max_isometric_force));
  return e;
}

// The names of the forces already in the ForceSet's objects.
std::set<std::string> force_names(const XMLElement& objects) {
  std::set<std::string> names;
  for (const XMLElement* f = objects.FirstChildElement(); f != nullptr; f = f->NextSiblingElement())
    if (f->Attribute("name") != nullptr) names.insert(f->Attribute("name"));
  return names;
}

// Refuses an actuator whose name is taken (adding it to `taken`) or whose bodies are missing.
void check(const io::osim::Muscle& m, const Document& d, std::set<std::string>& taken,
           const std::filesystem::path& base) {
  const std::string where = "write_fibres_osim: actuator '" + m.name + "'";
  if (!taken.insert(m.name).second)
    throw std::invalid_argument(where + ": a force of that name is in " + base.string());
  for (const auto& p : m.path_points)
    if (d.bodies.count(p.body) == 0)
      throw std::invalid_argument(where + ": region '" + p.body + "' has no body of its name in " + base.string());
}

}  // namespace

void extend_osim_document(const std::filesystem::path& base, const std::filesystem::path& out,
                          const std::vector<io::osim::Muscle>& actuators) {
  XMLDocument doc;
  load(doc, base);
  const Document d = layout(doc, base);
  XMLElement* force_set = child(doc, *d.model, "ForceSet");
  XMLElement* objects = force_set->FirstChildElement("objects");
  if (objects == nullptr) objects = force_set->InsertFirstChild(doc.NewElement("objects"))->ToElement();
  std::set<std::string> taken = force_names(*objects);
  for (const auto& m : actuators) check(m, d, taken, base);
  for (const auto& m : actuators) objects->InsertEndChild(actuator(doc, m, d));
  if (doc.SaveFile(out.string().c_str()) != tinyxml2::XML_SUCCESS)
    throw io::IoError("write_fibres_osim: cannot write '" + out.string() + "': " + doc.ErrorStr());
}

}  // namespace msk::fibres::detail
