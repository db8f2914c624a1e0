// A model as a self-contained manifest: meshes as VTP files, everything else inline.
#include <atlas/manifest.hpp>
#include <io/error.hpp>
#include <io/vtp.hpp>

#include "manifest_internal.hpp"
#include "proto_convert.hpp"

#include <cctype>

namespace msk::atlas {
namespace {

namespace fs = std::filesystem;

// Mesh names become file names: keep them portable.
std::string file_stem(const std::string& name) {
  std::string out = name;
  for (char& c : out)
    if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-' && c != '.') c = '_';
  return out.empty() ? "mesh" : out;
}

}  // namespace

void export_manifest(const model::PatientModel& model, const std::filesystem::path& path) {
  msk::atlas::Manifest manifest;
  manifest.set_subject(model.subject);
  manifest.set_mesh_length_unit_m(1.0);
  const fs::path mesh_dir_name = path.stem().string() + "_meshes";
  const fs::path mesh_dir = path.parent_path() / mesh_dir_name;
  std::error_code ec;
  fs::create_directories(mesh_dir, ec);
  if (ec) throw io::IoError("cannot create '" + mesh_dir.string() + "': " + ec.message());
  for (size_t i = 0; i < model.meshes.size(); ++i) {
    const auto& part = model.meshes[i];
    // The index keeps two meshes whose names sanitise alike apart.
    const fs::path file = mesh_dir_name / (std::to_string(i) + "_" + file_stem(part.name) + ".vtp");
    io::write_vtp(path.parent_path() / file, {.mesh = part.mesh});
    auto* p = manifest.add_parts();
    p->set_name(part.name);
    p->add_files(file.generic_string());
    p->set_kind(static_cast<msk::atlas::PartKind>(part.kind));
    p->set_region(part.region);
  }
  for (const auto& r : model.regions) {
    auto* pr = manifest.add_regions();
    pr->set_name(r.name);
    pr->set_parent(r.parent);
    detail::to_proto(r.rest_pose, pr->mutable_rest_pose());
    if (r.landmarks.empty()) continue;
    auto* source = manifest.add_landmarks();
    source->set_region(r.name);
    for (const auto& l : r.landmarks) detail::to_proto(l, source->add_inline_landmarks());
  }
  for (const auto& j : model.joints) detail::to_proto(j, manifest.add_joints());
  for (const auto& m : model.muscles) detail::to_proto(m, manifest.add_muscles());
  write_manifest_text(path, detail::print_manifest(manifest),
                      "Exported from model '" + model.subject + "' revision " + std::to_string(model.revision) + " (" +
                          model.source + "); meshes in " + mesh_dir_name.string() + "/.");
}

}  // namespace msk::atlas
