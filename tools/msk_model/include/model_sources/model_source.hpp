#pragma once
// Where msk-model gets a model or a mesh from: a bundle, a mesh file, or the phantom.
#include <model/patient_model.hpp>

#include <filesystem>
#include <ostream>
#include <string>

namespace msk::cli {

/// Where msk-model reads a model from.
struct ModelSource {
  std::filesystem::path path;       ///< .mskb bundle, atlas manifest (.textproto/.txtpb) or mesh file
  bool phantom = false;             ///< the built-in phantom instead of a file
  double unit_m = 1.0;              ///< metres per mesh-file unit (mesh files only)
  std::filesystem::path data_root;  ///< where a manifest's files are (else $MSK_DATA_ROOT)
  std::filesystem::path osim;       ///< an OpenSim model instead (at its default pose)
  bool osim_meshes = false;         ///< with `osim`: load the bodies' meshes as bone parts
};

/// The model `source` names (a mesh file becomes a one-part model; an .osim model becomes
/// regions, markers and joints at its default pose, see atlas/osim_patient.hpp, whose
/// approximations and skipped meshes are printed to `warnings` when it is set).
/// \throws io::IoError, io::ParseError, model::ModelError, std::invalid_argument (unknown kind of file).
model::PatientModel load_model(const ModelSource& source, std::ostream* warnings = nullptr);

/// The manifest text behind `source`: the manifest itself, or the one a bundle stores;
/// empty for mesh files, generated bundles and the phantom.
std::string manifest_text_of(const ModelSource& source);

/// True when `path` names a model bundle.
bool is_bundle(const std::filesystem::path& path);

/// True when `path` names an atlas manifest (protobuf text format).
bool is_manifest(const std::filesystem::path& path);

}  // namespace msk::cli
