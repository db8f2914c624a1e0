// The model message (PROTOCOL.md, `model`): regions, meshes with their arrays, muscles, joints
// and marker names; encoded once per model revision or marker set.
#include "scene_item.hpp"

namespace msk::viewer {

namespace {

using nlohmann::json;

const char* kind_name(model::PartKind kind) {
  switch (kind) {
    case model::PartKind::bone:
      return "bone";
    case model::PartKind::muscle:
      return "muscle";
    case model::PartKind::skin:
      return "skin";
    case model::PartKind::obstacle:
      return "obstacle";
  }
  return "bone";
}

json pose_json(const model::Pose& p) {
  const auto& q = p.rotation;
  const auto& t = p.translation;
  return {{"q", {q.w(), q.x(), q.y(), q.z()}}, {"t", {t.x(), t.y(), t.z()}}};
}

/// The mesh's vertices (row by row) and triangles as arrays.
std::pair<Array, Array> mesh_arrays(const geometry::TriangleMesh& mesh) {
  std::vector<float> xyz;
  xyz.reserve(3 * static_cast<size_t>(mesh.vertex_count()));
  for (Eigen::Index i = 0; i < mesh.vertex_count(); ++i)
    for (int k = 0; k < 3; ++k) xyz.push_back(static_cast<float>(mesh.vertices(i, k)));
  std::vector<uint32_t> tri;
  tri.reserve(3 * static_cast<size_t>(mesh.triangle_count()));
  for (Eigen::Index i = 0; i < mesh.triangle_count(); ++i)
    for (int k = 0; k < 3; ++k) tri.push_back(static_cast<uint32_t>(mesh.triangles(i, k)));
  return {float_array(xyz), index_array(tri)};
}

}  // namespace

void Scene::encode_model() {
  // Called under the lock, with a model.
  const auto& m = *model_;
  json header = {{"type", "model"}, {"subject", m.subject}, {"revision", m.revision}, {"source", m.source}};
  json regions = json::array(), meshes = json::array(), muscles = json::array(), joints = json::array();
  for (const auto& r : m.regions)
    regions.push_back({{"name", r.name}, {"parent", r.parent}, {"rest", pose_json(r.rest_pose)}});
  MessageBuilder builder;
  std::vector<std::pair<Array, Array>> arrays;
  arrays.reserve(m.meshes.size());  // the builder keeps pointers to them
  for (const auto& part : m.meshes) {
    arrays.push_back(mesh_arrays(part.mesh));
    meshes.push_back({{"name", part.name},
                      {"kind", kind_name(part.kind)},
                      {"region", part.region},
                      {"vertices", builder.add(arrays.back().first)},
                      {"triangles", builder.add(arrays.back().second)}});
  }
  for (const auto& mu : m.muscles) {
    json lines = json::array();
    for (const auto& l : mu.lines) lines.push_back(l.name);
    muscles.push_back({{"name", mu.name},
                       {"mesh", mu.mesh_part},
                       {"origin", mu.origin_region},
                       {"insertion", mu.insertion_region},
                       {"lines", std::move(lines)},
                       {"fibre_count", mu.fibre_count},
                       {"fibre_segments", mu.fibre_segments}});
  }
  for (const auto& j : m.joints) {
    json coordinates = json::array();
    for (const auto& c : j.coordinates) coordinates.push_back(c.name);
    joints.push_back({{"name", j.name},
                      {"parent", j.parent_region},
                      {"child", j.child_region},
                      {"coordinates", std::move(coordinates)}});
  }
  header["regions"] = std::move(regions);
  header["meshes"] = std::move(meshes);
  header["muscles"] = std::move(muscles);
  header["joints"] = std::move(joints);
  header["markers"] = marker_names_;
  model_message_ = std::make_shared<const std::string>(builder.finish(header));
  ++model_generation_;
  ++version_;
}

}  // namespace msk::viewer
