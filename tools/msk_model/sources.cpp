#include "sources.hpp"

#include <atlas/bundle.hpp>
#include <io/mesh_file.hpp>
#include <model/phantom.hpp>

namespace msk::cli {

bool is_bundle(const std::filesystem::path& path) { return path.extension() == ".mskb"; }

model::PatientModel load_model(const std::filesystem::path& path, bool phantom, double unit_m) {
  if (phantom) return model::make_phantom_model();
  if (is_bundle(path)) return atlas::read_bundle(path);
  io::PolyData data = io::read_mesh(path, {.length_unit_m = unit_m});
  model::PatientModel m{.subject = path.stem().string(), .source = path.string()};
  m.meshes.push_back({.name = path.stem().string(), .kind = model::PartKind::bone, .mesh = std::move(data.mesh)});
  return m;
}

}  // namespace msk::cli
