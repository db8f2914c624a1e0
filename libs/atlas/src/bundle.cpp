#include <atlas/bundle.hpp>

#include <io/error.hpp>

#include "proto_convert.hpp"

#include <google/protobuf/text_format.h>

#include <cmath>
#include <fstream>
#include <sstream>

namespace msk::atlas {
namespace {

using io::ParseError;
using io::Position;

[[noreturn]] void fail(const std::string& name, const std::string& what) {
  throw ParseError(name, Position::byte_offset, 0, what);
}

model::MeshPart mesh_from_proto(const msk::atlas::MeshData& m, const std::string& name) {
  const std::string where = "mesh '" + m.name() + "'";
  if (m.vertices_size() % 3 != 0 || m.triangles_size() % 3 != 0)
    fail(name, where + ": vertex or triangle array length is not a multiple of 3");
  if (m.kind() < 0 || m.kind() > 3) fail(name, where + ": unknown part kind");
  model::MeshPart part{.name = m.name(), .kind = static_cast<model::PartKind>(m.kind()), .region = m.region()};
  const int n = m.vertices_size() / 3;
  part.mesh.vertices.resize(n, 3);
  for (int i = 0; i < m.vertices_size(); ++i) {
    if (!std::isfinite(m.vertices(i))) fail(name, where + ": vertex " + std::to_string(i / 3) + " is not finite");
    part.mesh.vertices.data()[i] = m.vertices(i);
  }
  part.mesh.triangles.resize(m.triangles_size() / 3, 3);
  for (int i = 0; i < m.triangles_size(); ++i) {
    if (m.triangles(i) < 0 || m.triangles(i) >= n)
      fail(name, where + ": triangle " + std::to_string(i / 3) + " refers to vertex " + std::to_string(m.triangles(i)));
    part.mesh.triangles.data()[i] = m.triangles(i);
  }
  return part;
}

// proto3 enums are open: a hostile bundle may carry any number.
void check_enums(const msk::atlas::Bundle& b, const std::string& name) {
  for (const auto& j : b.joints())
    if (j.joint().kind() < 0 || j.joint().kind() > 3)
      fail(name, "joint '" + j.joint().name() + "': unknown joint kind");
  for (const auto& m : b.muscles()) {
    if (m.muscle().fibre_template() < 0 || m.muscle().fibre_template() > 3)
      fail(name, "muscle '" + m.muscle().name() + "': unknown fibre template");
    for (const auto& o : m.muscle().obstacles())
      if (o.shape() < 0 || o.shape() > 3) fail(name, "obstacle '" + o.name() + "': unknown shape");
  }
}

}  // namespace

std::string serialize_bundle(const model::PatientModel& model, const std::string& manifest_text) {
  msk::atlas::Bundle b;
  if (!manifest_text.empty() && !google::protobuf::TextFormat::ParseFromString(manifest_text, b.mutable_manifest()))
    throw std::invalid_argument("serialize_bundle: the manifest text does not parse");
  b.set_subject(model.subject);
  b.set_revision(model.revision);
  b.set_source(model.source);
  for (const auto& r : model.regions) {
    auto* pr = b.add_regions();
    pr->mutable_region()->set_name(r.name);
    pr->mutable_region()->set_parent(r.parent);
    detail::to_proto(r.rest_pose, pr->mutable_region()->mutable_rest_pose());
    for (const auto& l : r.landmarks) detail::to_proto(l, pr->add_landmarks());
  }
  for (const auto& j : model.joints) detail::to_proto(j, b.add_joints()->mutable_joint());
  for (const auto& m : model.meshes) {
    auto* pm = b.add_meshes();
    pm->set_name(m.name);
    pm->set_kind(static_cast<msk::atlas::PartKind>(m.kind));
    pm->set_region(m.region);
    pm->mutable_vertices()->Add(m.mesh.vertices.data(), m.mesh.vertices.data() + m.mesh.vertices.size());
    pm->mutable_triangles()->Add(m.mesh.triangles.data(), m.mesh.triangles.data() + m.mesh.triangles.size());
  }
  for (const auto& mu : model.muscles) detail::to_proto(mu, b.add_muscles()->mutable_muscle());
  return b.SerializeAsString();
}

model::PatientModel parse_bundle(const std::string& bytes, const std::string& name) {
  msk::atlas::Bundle b;
  if (!b.ParseFromString(bytes)) fail(name, "not a model bundle (protobuf msk.atlas.Bundle does not parse)");
  check_enums(b, name);
  model::PatientModel model{.subject = b.subject(), .revision = b.revision(), .source = b.source()};
  for (const auto& r : b.regions()) {
    model::Region region{.name = r.region().name(),
                         .parent = r.region().parent(),
                         .rest_pose = detail::from_proto(r.region().rest_pose())};
    for (const auto& l : r.landmarks()) region.landmarks.push_back(detail::from_proto(l));
    model.regions.push_back(std::move(region));
  }
  for (const auto& j : b.joints()) model.joints.push_back(detail::from_proto(j.joint()));
  for (const auto& m : b.meshes()) model.meshes.push_back(mesh_from_proto(m, name));
  for (const auto& mu : b.muscles()) model.muscles.push_back(detail::from_proto(mu.muscle()));
  return model;
}

namespace {
std::string read_file(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw io::IoError("cannot read '" + path.string() + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}
}  // namespace

void write_bundle(const std::filesystem::path& path, const model::PatientModel& model,
                  const std::string& manifest_text) {
  const std::string bytes = serialize_bundle(model, manifest_text);
  std::ofstream out(path, std::ios::binary);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out) throw io::IoError("cannot write '" + path.string() + "'");
}

model::PatientModel read_bundle(const std::filesystem::path& path) {
  return parse_bundle(read_file(path), path.string());
}

std::string bundle_manifest_text(const std::filesystem::path& path) {
  msk::atlas::Bundle b;
  if (!b.ParseFromString(read_file(path))) fail(path.string(), "not a model bundle");
  if (b.manifest().ByteSizeLong() == 0) return {};
  std::string text;
  google::protobuf::TextFormat::PrintToString(b.manifest(), &text);
  return text;
}

}  // namespace msk::atlas
