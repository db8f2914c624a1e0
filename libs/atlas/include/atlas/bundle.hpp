#pragma once
/// \file Binary model bundles (protobuf `msk.atlas.Bundle`): a whole resolved model in one
/// file, so services can start from it without the atlas sources.
#include <model/patient_model.hpp>

#include <filesystem>
#include <string>

namespace msk::atlas {

/// Writes `model` as a bundle; `manifest_text` (protobuf text of the manifest it was built
/// from, may be empty) is stored with it. \throws io::IoError when the file cannot be written.
void write_bundle(const std::filesystem::path& path, const model::PatientModel& model,
                  const std::string& manifest_text = {});

/// Reads a bundle. \throws io::IoError (unreadable), io::ParseError (not a bundle, or
/// inconsistent arrays, indices out of range, NaN), naming the file.
model::PatientModel read_bundle(const std::filesystem::path& path);

/// The manifest text stored in a bundle (empty when it was generated, e.g. the phantom).
std::string bundle_manifest_text(const std::filesystem::path& path);

/// In-memory variants (the fuzz target uses parse_bundle).
std::string serialize_bundle(const model::PatientModel& model, const std::string& manifest_text = {});
model::PatientModel parse_bundle(const std::string& bytes, const std::string& name);

}  // namespace msk::atlas
