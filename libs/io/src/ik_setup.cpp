#include <io/ik_setup.hpp>

#include "model_xml.hpp"

#include <cmath>
#include <limits>

namespace msk::io {
namespace {

using model_xml::Reader;
using tinyxml2::XMLElement;

IkCoordinateTask::ValueType value_type_of(const Reader& r, const XMLElement& task) {
  const auto* e = Reader::child(task, "value_type");
  const std::string t = e ? Reader::text(*e) : "default_value";
  if (t == "default_value") return IkCoordinateTask::ValueType::default_value;
  if (t == "manual_value") return IkCoordinateTask::ValueType::manual_value;
  if (t == "from_file") return IkCoordinateTask::ValueType::from_file;
  r.fail(*e, "value_type '" + t + "' is none of default_value, manual_value, from_file");
}

double weight_of(const Reader& r, const XMLElement& task) {
  const double w = r.number_or(task, "weight", 1.0);
  if (w < 0) r.fail(task, "a negative weight");
  return w;
}

void read_tasks(const Reader& r, const XMLElement& tool, IkSetup& out) {
  const XMLElement* set = Reader::child(tool, "IKTaskSet");
  const XMLElement* objects = set ? Reader::child(*set, "objects") : nullptr;
  if (!objects) return;
  for (const XMLElement* t = objects->FirstChildElement(); t; t = t->NextSiblingElement()) {
    const std::string tag = t->Name();
    if (tag == "IKMarkerTask") {
      out.marker_tasks.push_back({r.attribute(*t, "name"), r.boolean_or(*t, "apply", true), weight_of(r, *t)});
    } else if (tag == "IKCoordinateTask") {
      out.coordinate_tasks.push_back({.name = r.attribute(*t, "name"),
                                      .apply = r.boolean_or(*t, "apply", true),
                                      .weight = weight_of(r, *t),
                                      .value_type = value_type_of(r, *t),
                                      .value = r.number_or(*t, "value", 0.0)});
    } else {
      r.fail(*t, "not an IKMarkerTask or IKCoordinateTask");
    }
  }
}

}  // namespace

IkSetup parse_ik_setup(std::span<const std::byte> bytes, const std::string& name) {
  const Reader r(name);
  tinyxml2::XMLDocument doc;
  r.parse(doc, model_xml::to_utf8_text(bytes, name));
  const XMLElement* root = doc.RootElement();
  if (!root) throw ParseError(name, Position::line, 1, "no root element");
  const XMLElement* tool =
      std::string(root->Name()) == "InverseKinematicsTool" ? root : Reader::child(*root, "InverseKinematicsTool");
  if (!tool) r.fail(*root, "no InverseKinematicsTool");
  IkSetup s;
  s.name = tool->Attribute("name") ? tool->Attribute("name") : "";
  const auto path = [&](const char* key) {
    return std::filesystem::path(model_xml::normalise_separators(Reader::text_or(*tool, key, "")));
  };
  s.model_file = path("model_file");
  s.marker_file = path("marker_file");
  s.coordinate_file = path("coordinate_file");
  s.output_motion_file = path("output_motion_file");
  s.results_directory = path("results_directory");
  if (const XMLElement* w = Reader::child(*tool, "constraint_weight"))
    s.constraint_weight = Reader::text(*w) == "Infinity" ? std::numeric_limits<double>::infinity() : r.number(*w);
  s.accuracy = r.number_or(*tool, "accuracy", 1e-5);
  if (!(s.accuracy > 0)) r.fail(*tool, "accuracy must be positive");
  if (const XMLElement* t = Reader::child(*tool, "time_range")) {
    const auto v = r.numbers(*t, 2);
    if (!(v[1] >= v[0])) r.fail(*t, "time_range ends before it starts");
    s.time_range = std::array{v[0], v[1]};
  }
  s.report_errors = r.boolean_or(*tool, "report_errors", true);
  read_tasks(r, *tool, s);
  return s;
}

IkSetup read_ik_setup(const std::filesystem::path& path) {
  const auto bytes = model_xml::read_file(path);
  return parse_ik_setup(bytes, path.string());
}

}  // namespace msk::io
