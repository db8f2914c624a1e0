// Patient landmarks from a 3D Slicer markups file (.mrk.json; see scaling/patient_landmarks.hpp).
//
// Follows what Slicer's own reader (vtkMRMLMarkupsJsonStorageNode) accepts: coordinateSystem
// defaults to LPS when absent, coordinateUnits defaults to mm and may be a plain string or a UCUM
// coded entry ({"codeValue": "mm", ...}), and a control point without positionStatus is defined.
// Points that are not placed (positionStatus undefined, preview or missing) are skipped: their
// "position" is a placeholder, not a measurement. Points are read as bony landmarks (Slicer
// points are picked on the imaged bone).
#include <io/error.hpp>
#include <scaling/patient_landmarks.hpp>

#include "csv_table.hpp"
#include "json_locate.hpp"

#include <nlohmann/json.hpp>

#include <map>

namespace msk::scaling {

namespace {

using json_locate::Path;
using nlohmann::json;

/// The file being read, for errors: every error names the file, the byte offset of the value at
/// fault and its JSON pointer.
struct Context {
  std::string file;
  std::string_view text;

  [[noreturn]] void fail(const Path& path, const std::string& reason) const {
    throw io::ParseError(file, io::Position::byte_offset, json_locate::offset_of(text, path),
                         json_locate::pointer(path) + ": " + reason);
  }
};

Path child(Path path, json_locate::Step step) {
  path.push_back(std::move(step));
  return path;
}

// nlohmann reports a number too large for a double (out_of_range.406) without a position, but
// quotes the literal: find the literal in the text.
uint64_t offset_of_quoted_literal(std::string_view text, std::string_view message) {
  const size_t close = message.rfind('\'');
  const size_t open = close == std::string_view::npos || close == 0 ? close : message.rfind('\'', close - 1);
  if (open == std::string_view::npos || close == std::string_view::npos || open == close) return 0;
  const size_t at = text.find(message.substr(open + 1, close - open - 1));
  return at == std::string_view::npos ? 0 : at;
}

json parse(const Context& c) {
  try {
    return json::parse(c.text);
  } catch (const json::parse_error& e) {
    // nlohmann counts bytes from 1 (and n + 1 at the end of the input); ParseError from 0.
    throw io::ParseError(c.file, io::Position::byte_offset, e.byte > 0 ? e.byte - 1 : 0,
                         std::string("invalid JSON: ") + e.what());
  } catch (const json::exception& e) {
    throw io::ParseError(c.file, io::Position::byte_offset, offset_of_quoted_literal(c.text, e.what()),
                         std::string("invalid JSON: ") + e.what());
  }
}

const json* member(const json& object, const char* key) {
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

// Metres per coordinate unit of one markup.
double unit_m(const Context& c, const json& markup, const Path& path) {
  const json* u = member(markup, "coordinateUnits");
  if (u == nullptr) return 0.001;
  const Path at = child(path, "coordinateUnits");
  std::string unit;
  if (u->is_string()) {
    unit = u->get<std::string>();
  } else if (const json* code = u->is_object() ? member(*u, "codeValue") : nullptr; code && code->is_string()) {
    unit = code->get<std::string>();
  } else {
    c.fail(at, "expected a unit string or a coded entry with a codeValue");
  }
  if (unit == "mm") return 0.001;
  if (unit == "m") return 1.0;
  c.fail(at, "unsupported unit '" + unit.substr(0, 20) + "' (expected mm or m)");
}

// True when the markup's coordinates are LPS (to be converted to RAS).
bool is_lps(const Context& c, const json& markup, const Path& path) {
  const json* s = member(markup, "coordinateSystem");
  if (s == nullptr) return true;
  if (s->is_string() && s->get<std::string>() == "LPS") return true;
  if (s->is_string() && s->get<std::string>() == "RAS") return false;
  c.fail(child(path, "coordinateSystem"), "expected \"LPS\" or \"RAS\"");
}

// False for a control point that was never placed.
bool is_defined(const Context& c, const json& point, const Path& path) {
  const json* s = member(point, "positionStatus");
  if (s == nullptr) return true;
  const std::string status = s->is_string() ? s->get<std::string>() : std::string();
  if (status == "defined") return true;
  if (status == "undefined" || status == "preview" || status == "missing") return false;
  c.fail(child(path, "positionStatus"), "expected defined, undefined, preview or missing");
}

Eigen::Vector3d position(const Context& c, const json& point, const Path& path) {
  const json* p = member(point, "position");
  const Path at = child(path, "position");
  if (p == nullptr) c.fail(path, "control point without \"position\"");
  if (!p->is_array() || p->size() != 3) c.fail(at, "expected an array of 3 numbers");
  Eigen::Vector3d v;
  for (size_t k = 0; k < 3; ++k) {
    if (!(*p)[k].is_number()) c.fail(child(at, k), "not a number");
    v[static_cast<Eigen::Index>(k)] = (*p)[k].get<double>();
  }
  return v;
}

std::string label(const Context& c, const json& point, const Path& path) {
  const json* l = member(point, "label");
  if (l == nullptr) c.fail(path, "control point without \"label\"");
  if (!l->is_string() || l->get<std::string>().empty()) c.fail(child(path, "label"), "expected a non-empty string");
  return l->get<std::string>();
}

void read_markup(const Context& c, const json& markup, const Path& path, PatientLandmarks& out,
                 std::map<std::string, Path>& seen) {
  if (!markup.is_object()) c.fail(path, "expected an object");
  const json* points = member(markup, "controlPoints");
  if (points == nullptr) c.fail(path, "markup without \"controlPoints\"");
  if (!points->is_array()) c.fail(child(path, "controlPoints"), "expected an array");
  const double scale = unit_m(c, markup, path);
  const bool lps = is_lps(c, markup, path);
  for (size_t k = 0; k < points->size(); ++k) {
    const Path at = child(child(path, "controlPoints"), k);
    const json& point = (*points)[k];
    if (!point.is_object()) c.fail(at, "expected an object");
    if (!is_defined(c, point, at)) continue;
    PatientLandmark l;
    l.name = label(c, point, at);
    if (const auto [it, inserted] = seen.emplace(l.name, at); !inserted)
      c.fail(child(at, "label"),
             "duplicate label '" + l.name + "' (first at " + json_locate::pointer(it->second) + ")");
    l.position = position(c, point, at) * scale;
    if (lps) l.position.head<2>() = -l.position.head<2>();  // LPS -> RAS, as Slicer does on load
    if (!l.position.allFinite()) c.fail(child(at, "position"), "not finite");
    out.landmarks.push_back(std::move(l));
  }
}

}  // namespace

PatientLandmarks read_slicer_markups(const std::filesystem::path& path) {
  const std::string text = csv::read_file(path);
  const Context c{path.string(), text};
  const json doc = parse(c);
  if (!doc.is_object()) c.fail({}, "expected a JSON object");
  const json* markups = member(doc, "markups");
  if (markups == nullptr) c.fail({}, "no \"markups\" array");
  if (!markups->is_array()) c.fail({"markups"}, "expected an array");
  PatientLandmarks out;
  out.source = c.file;
  std::map<std::string, Path> seen;
  for (size_t i = 0; i < markups->size(); ++i) read_markup(c, (*markups)[i], {"markups", i}, out, seen);
  if (out.landmarks.empty()) c.fail({"markups"}, "no defined control points");
  return out;
}

}  // namespace msk::scaling
