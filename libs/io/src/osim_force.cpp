// Muscles (GeometryPath: PathPoint, ConditionalPathPoint, MovingPathPoint, PathWrap) and
// markers of the .osim reader.
#include "osim_internal.hpp"

#include <cmath>

namespace msk::io::osim::detail {

namespace {

constexpr std::array<const char*, 3> kLocation{"x_location", "y_location", "z_location"};
constexpr std::array<const char*, 3> kCoordinate3x{"x_coordinate", "y_coordinate", "z_coordinate"};
constexpr std::array<const char*, 3> kCoordinate4x{"socket_x_coordinate", "socket_y_coordinate", "socket_z_coordinate"};

bool is_muscle_class(std::string_view tag) {
  return tag.find("Muscle") != std::string_view::npos || tag == "PathActuator";
}

// The coordinate reference of `e` (3.x element `name3x`, 4.x `name4x`), or nullptr.
const XMLElement* coordinate_element(const XMLElement& e, const char* name3x, const char* name4x) {
  const XMLElement* c = Reader::child(e, name4x);
  return c != nullptr ? c : Reader::child(e, name3x);
}

void read_conditional(const Reader& reader, const XMLElement& e, const CoordinateResolver& coordinate, PathPoint& p) {
  const XMLElement* c = coordinate_element(e, "coordinate", "socket_coordinate");
  if (c == nullptr) reader.fail(e, "missing <socket_coordinate> (<coordinate> in 3.x)");
  p.coordinate = coordinate(*c, Reader::text(*c));
  const XMLElement& range = reader.require(e, "range");
  const auto r = reader.numbers(range, 2);
  if (r[0] > r[1]) reader.fail(range, "minimum exceeds maximum");
  p.range = {r[0], r[1]};
}

void read_moving(const Reader& reader, const XMLElement& e, const CoordinateResolver& coordinate, PathPoint& p) {
  bool any = false;
  for (std::size_t k = 0; k < 3; ++k) {
    const XMLElement* c = coordinate_element(e, kCoordinate3x[k], kCoordinate4x[k]);
    if (c != nullptr) p.moving_coordinates[k] = coordinate(*c, Reader::text(*c));
    p.location_functions[k] = find_function(reader, e, kLocation[k]);
    if (p.location_functions[k] && c == nullptr) {
      reader.fail(e, std::string(kLocation[k]) + " has no coordinate");
    }
    any = any || p.location_functions[k].has_value();
  }
  if (!any) reader.fail(e, "moving path point without location functions");
}

PathPoint read_path_point(const Reader& reader, const XMLElement& e, const AttachmentResolver& attach,
                          const CoordinateResolver& coordinate) {
  PathPoint p;
  const std::string_view tag = e.Name();
  if (tag == "PathPoint") {
    p.type = PathPointType::path_point;
  } else if (tag == "ConditionalPathPoint") {
    p.type = PathPointType::conditional_path_point;
  } else if (tag == "MovingPathPoint") {
    p.type = PathPointType::moving_path_point;
  } else {
    reader.fail(e, "unsupported path point class");
  }
  p.name = reader.attribute(e, "name");
  const Placement at = attach(e);
  p.body = at.body;
  if (p.type == PathPointType::moving_path_point) {
    if (!is_identity(at.in_body)) reader.fail(e, "moving path point on an offset frame is not supported");
    p.location = reader.vec3_or(e, "location", Vec3::Zero());
    read_moving(reader, e, coordinate, p);
    return p;
  }
  p.location = reader.vec3(reader.require(e, "location"));
  if (!is_identity(at.in_body)) p.location = at.in_body * p.location;
  if (p.type == PathPointType::conditional_path_point) read_conditional(reader, e, coordinate, p);
  return p;
}

PathWrap read_path_wrap(const Reader& reader, const XMLElement& e, const Model& model) {
  PathWrap w;
  const XMLElement& object = reader.require(e, "wrap_object");
  w.wrap_object = Reader::text(object);
  if (model.find_wrap_object(w.wrap_object) == nullptr) reader.fail(object, "unknown wrap object '" + w.wrap_object + "'");
  w.method = Reader::text_or(e, "method", "hybrid");
  if (const XMLElement* range = Reader::child(e, "range")) {
    const auto r = reader.numbers(*range, 2);
    for (std::size_t k = 0; k < 2; ++k) {
      if (std::abs(r[k]) > 1e9 || r[k] != std::floor(r[k])) reader.fail(*range, "range values must be integers");
      w.range[k] = static_cast<int>(r[k]);
    }
  }
  return w;
}

Muscle read_muscle(const Reader& reader, const XMLElement& e, const Model& model, const AttachmentResolver& attach,
                   const CoordinateResolver& coordinate) {
  Muscle m;
  m.name = reader.attribute(e, "name");
  m.type = e.Name();
  if (m.type == "PathActuator") {
    m.max_isometric_force = reader.number_or(e, "optimal_force", 1.0);
  } else {
    m.max_isometric_force = reader.number_or(e, "max_isometric_force", m.max_isometric_force);
    m.optimal_fiber_length = reader.number_or(e, "optimal_fiber_length", m.optimal_fiber_length);
    m.tendon_slack_length = reader.number_or(e, "tendon_slack_length", m.tendon_slack_length);
    m.pennation_angle_at_optimal = reader.number_or(e, "pennation_angle_at_optimal", m.pennation_angle_at_optimal);
  }
  const XMLElement& path = reader.require(e, "GeometryPath");
  const XMLElement& points = reader.require(path, "PathPointSet");
  for (const XMLElement* p : set_objects(&points)) m.path_points.push_back(read_path_point(reader, *p, attach, coordinate));
  if (m.path_points.size() < 2) reader.fail(path, "a path needs at least two points");
  for (const XMLElement* w : set_objects(Reader::child(path, "PathWrapSet"))) {
    m.path_wraps.push_back(read_path_wrap(reader, *w, model));
  }
  return m;
}

}  // namespace

std::vector<Muscle> read_muscles(const Reader& reader, const XMLElement& force_set, const Model& model,
                                 const AttachmentResolver& attach, const CoordinateResolver& coordinate) {
  std::vector<Muscle> out;
  for (const XMLElement* f : set_objects(&force_set)) {
    if (is_muscle_class(f->Name())) out.push_back(read_muscle(reader, *f, model, attach, coordinate));
  }
  return out;
}

std::vector<Marker> read_markers(const Reader& reader, const XMLElement& marker_set, const AttachmentResolver& attach) {
  std::vector<Marker> out;
  for (const XMLElement* e : set_objects(&marker_set)) {
    if (std::string_view(e->Name()) != "Marker") continue;
    Marker m;
    m.name = reader.attribute(*e, "name");
    const Placement at = attach(*e);
    m.body = at.body;
    m.location = reader.vec3(reader.require(*e, "location"));
    if (!is_identity(at.in_body)) m.location = at.in_body * m.location;
    m.fixed = reader.boolean_or(*e, "fixed", false);
    out.push_back(std::move(m));
  }
  return out;
}

}  // namespace msk::io::osim::detail
