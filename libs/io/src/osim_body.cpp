// Bodies of the .osim reader: inertial properties, meshes (3.x and 4.x) and wrap objects.
#include "osim_internal.hpp"

namespace msk::io::osim::detail {

namespace {

constexpr std::array<const char*, 6> kInertia3x{"inertia_xx", "inertia_yy", "inertia_zz",
                                                 "inertia_xy", "inertia_xz", "inertia_yz"};

double positive(const Reader& reader, const XMLElement& owner, const char* name) {
  const XMLElement& e = reader.require(owner, name);
  const double v = reader.number(e);
  if (!(v > 0.0)) reader.fail(e, "must be positive");
  return v;
}

WrapObject read_wrap_object(const Reader& reader, const XMLElement& e) {
  WrapObject w;
  const std::string_view tag = e.Name();
  w.name = reader.attribute(e, "name");
  w.xyz_body_rotation = reader.vec3_or(e, "xyz_body_rotation", Vec3::Zero());
  w.translation = reader.vec3_or(e, "translation", Vec3::Zero());
  w.quadrant = Reader::text_or(e, "quadrant", "all");
  if (w.quadrant.empty()) w.quadrant = "all";
  w.active = reader.boolean_or(e, "active", true);
  if (tag == "WrapSphere") {
    w.type = WrapObjectType::wrap_sphere;
    w.radius = positive(reader, e, "radius");
  } else if (tag == "WrapCylinder") {
    w.type = WrapObjectType::wrap_cylinder;
    w.radius = positive(reader, e, "radius");
    w.length = positive(reader, e, "length");
  } else if (tag == "WrapEllipsoid") {
    w.type = WrapObjectType::wrap_ellipsoid;
    const XMLElement& d = reader.require(e, "dimensions");
    w.dimensions = reader.vec3(d);
    if (!(w.dimensions.minCoeff() > 0.0)) reader.fail(d, "must be positive");
  } else if (tag == "WrapTorus") {
    w.type = WrapObjectType::wrap_torus;
    w.inner_radius = positive(reader, e, "inner_radius");
    w.outer_radius = positive(reader, e, "outer_radius");
  } else {
    reader.fail(e, "unsupported wrap object class");
  }
  return w;
}

// Places `mesh` by `t` (identity keeps zeros exactly).
void place(Mesh& mesh, const Eigen::Isometry3d& t) {
  if (is_identity(t)) return;
  mesh.orientation = euler_xyz(t.linear());
  mesh.translation = t.translation();
}

// A 3.x "rX rY rZ tx ty tz" transform, or identity when absent.
Eigen::Isometry3d transform_3x(const Reader& reader, const XMLElement& e) {
  const XMLElement* t = Reader::child(e, "transform");
  if (t == nullptr) return Eigen::Isometry3d::Identity();
  const auto v = reader.numbers(*t, 6);
  return make_transform(Vec3(v[0], v[1], v[2]), Vec3(v[3], v[4], v[5]));
}

}  // namespace

void read_body_inertial(const Reader& reader, const XMLElement& e, Body& body) {
  body.mass = reader.number(reader.require(e, "mass"));
  if (body.mass < 0.0) reader.fail(e, "negative mass");
  body.mass_center = reader.vec3_or(e, "mass_center", Vec3::Zero());
  if (const XMLElement* inertia = Reader::child(e, "inertia")) {
    const auto v = reader.numbers(*inertia);
    if (v.size() != 6 && v.size() != 3) reader.fail(*inertia, "expected 6 (or 3 principal) values");
    std::copy(v.begin(), v.end(), body.inertia.begin());
    return;
  }
  for (std::size_t i = 0; i < kInertia3x.size(); ++i) body.inertia[i] = reader.number_or(e, kInertia3x[i], 0.0);
}

std::vector<WrapObject> read_wrap_objects(const Reader& reader, const XMLElement& e) {
  std::vector<WrapObject> out;
  for (const XMLElement* w : set_objects(Reader::child(e, "WrapObjectSet"))) out.push_back(read_wrap_object(reader, *w));
  return out;
}

std::vector<Mesh> read_meshes_3x(const Reader& reader, const XMLElement& body_element, const std::string& body) {
  std::vector<Mesh> out;
  const XMLElement* visible = Reader::child(body_element, "VisibleObject");
  if (visible == nullptr) return out;
  const Vec3 scale = reader.vec3_or(*visible, "scale_factors", Vec3::Ones());
  const Eigen::Isometry3d placement = transform_3x(reader, *visible);
  const auto add = [&](const std::string& file, const Vec3& own_scale, const Eigen::Isometry3d& own) {
    Mesh m;
    m.name = body + "_geom_" + std::to_string(out.size() + 1);
    m.mesh_file = model_xml::normalise_separators(file);
    m.scale_factors = scale.cwiseProduct(own_scale);
    place(m, placement * own);
    out.push_back(std::move(m));
  };
  for (const XMLElement* g : set_objects(Reader::child(*visible, "GeometrySet"))) {
    if (std::string_view(g->Name()) != "DisplayGeometry") continue;
    const XMLElement& file = reader.require(*g, "geometry_file");
    if (Reader::text(file).empty()) reader.fail(file, "empty geometry file name");
    add(Reader::text(file), reader.vec3_or(*g, "scale_factors", Vec3::Ones()), transform_3x(reader, *g));
  }
  if (const XMLElement* files = Reader::child(*visible, "geometry_files")) {  // the oldest 3.x layout
    const std::string names = Reader::text(*files);
    for (const auto word : model_xml::split_words(names)) add(std::string(word), Vec3::Ones(), Eigen::Isometry3d::Identity());
  }
  return out;
}

void read_meshes_4x(const Reader& reader, const XMLElement& owner, const std::string& owner_name, const Placement& at,
                    std::vector<Mesh>& out) {
  const XMLElement* list = Reader::child(owner, "attached_geometry");
  if (list == nullptr) return;
  for (const XMLElement* g = list->FirstChildElement("Mesh"); g != nullptr; g = g->NextSiblingElement("Mesh")) {
    const std::string frame = Reader::text_or(*g, "socket_frame", "..");
    if (frame != ".." && !frame.empty() && path_leaf(frame) != owner_name) {
      reader.fail(*g, "socket_frame '" + frame.substr(0, 200) + "' is not the geometry's owner '" + owner_name + "'");
    }
    Mesh m;
    const char* name = g->Attribute("name");
    m.name = name != nullptr ? std::string(name) : at.body + "_geom_" + std::to_string(out.size() + 1);
    const XMLElement& file = reader.require(*g, "mesh_file");
    m.mesh_file = model_xml::normalise_separators(Reader::text(file));
    if (m.mesh_file.empty()) reader.fail(file, "empty mesh file name");
    m.scale_factors = reader.vec3_or(*g, "scale_factors", Vec3::Ones());
    m.orientation = at.orientation;
    m.translation = at.translation;
    out.push_back(std::move(m));
  }
}

}  // namespace msk::io::osim::detail
