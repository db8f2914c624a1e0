#pragma once
// Where msk-model gets a model or a mesh from: a bundle, a mesh file, or the phantom.
#include <model/patient_model.hpp>

#include <filesystem>
#include <string>

namespace msk::cli {

/// A model from `path` (.mskb bundle, or any mesh file as a one-part model) or, when
/// `phantom` is set, the built-in phantom. `unit_m` is metres per mesh-file unit.
/// \throws io::IoError, io::ParseError, std::invalid_argument (unknown kind of file).
model::PatientModel load_model(const std::filesystem::path& path, bool phantom, double unit_m);

/// True when `path` names a model bundle.
bool is_bundle(const std::filesystem::path& path);

}  // namespace msk::cli
