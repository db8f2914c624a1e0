#include <model_sources/model_source.hpp>

#include <atlas/bundle.hpp>
#include <atlas/manifest.hpp>
#include <atlas/osim_patient.hpp>
#include <io/mesh_file.hpp>
#include <model/phantom.hpp>

namespace msk::cli {

bool is_bundle(const std::filesystem::path& path) { return path.extension() == ".mskb"; }

bool is_manifest(const std::filesystem::path& path) {
  return path.extension() == ".textproto" || path.extension() == ".txtpb";
}

model::PatientModel load_model(const ModelSource& source, std::ostream* warnings) {
  if (source.phantom) return model::make_phantom_model();
  if (!source.osim.empty()) {
    atlas::OsimPatient p = atlas::read_osim_patient(source.osim, {.load_meshes = source.osim_meshes});
    if (warnings != nullptr)
      for (const auto& w : p.warnings) *warnings << "msk-model: " << w << "\n";
    return std::move(p.model);
  }
  if (is_bundle(source.path)) return atlas::read_bundle(source.path);
  if (is_manifest(source.path)) return atlas::resolve_manifest(source.path, {.data_root = source.data_root});
  io::PolyData data = io::read_mesh(source.path, {.length_unit_m = source.unit_m});
  model::PatientModel m{.subject = source.path.stem().string(), .source = source.path.string()};
  m.meshes.push_back(
      {.name = source.path.stem().string(), .kind = model::PartKind::bone, .mesh = std::move(data.mesh)});
  return m;
}

std::string manifest_text_of(const ModelSource& source) {
  if (source.phantom) return {};
  if (is_bundle(source.path)) return atlas::bundle_manifest_text(source.path);
  if (is_manifest(source.path)) return atlas::read_manifest_text(source.path);
  return {};
}

}  // namespace msk::cli
