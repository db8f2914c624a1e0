#pragma once
/// \file Atlas manifests (protobuf text format of `msk.atlas.Manifest`, proto/msk/atlas.proto):
/// reading them, resolving them against a data root into a patient model, and exporting a
/// model back as a self-contained manifest with its meshes.
#include <model/errors.hpp>
#include <model/patient_model.hpp>

#include <filesystem>
#include <string>

namespace msk::atlas {

/// How a manifest is resolved.
struct ResolveOptions {
  /// Directory the manifest's relative file names resolve against first. Empty: the
  /// environment variable MSK_DATA_ROOT, when set. Files not found there are looked up next
  /// to the manifest.
  std::filesystem::path data_root;
  /// Repair each mesh part after reading (merge coincident vertices, drop degenerate and
  /// duplicate-opposite triangles, drop unreferenced points).
  bool repair_meshes = true;
};

/// The text of the manifest at `path`, checked to parse.
/// \throws io::IoError (unreadable), io::ParseError (file and line of the first text-format error).
std::string read_manifest_text(const std::filesystem::path& path);

/// The manifest `text` printed in protobuf's canonical text form (comments and layout
/// dropped, fields in number order): two manifests are the same when these are equal.
/// \throws io::ParseError naming `name` and the line when the text does not parse.
std::string canonical_manifest_text(const std::string& text, const std::string& name = "manifest");

/// Resolves the manifest at `path` into a model: reads the meshes (merging the files of one
/// part), the .nms landmark clouds and the .osim markers, joints, muscle paths and wrap
/// objects it names; converts everything to metres in the mesh frame. The model's source is
/// the manifest path, its revision 1.
/// \throws io::IoError (a file not found under the data root nor beside the manifest),
///   io::ParseError (the manifest or a file it names is malformed),
///   model::ModelError (a name the manifest uses is missing: cloud, body, marker, muscle,
///   joint, landmark, region; or an .osim feature the model cannot hold, e.g. a MovingPathPoint).
model::PatientModel resolve_manifest(const std::filesystem::path& path, const ResolveOptions& options = {});

/// As resolve_manifest, from manifest text; relative files resolve against options.data_root
/// then `base_directory`. `name` names the manifest in errors.
model::PatientModel resolve_manifest_text(const std::string& text, const std::string& name,
                                          const std::filesystem::path& base_directory,
                                          const ResolveOptions& options = {});

/// Writes manifest `text` (checked to parse) to `path` under the proto-file header, with
/// `comment` (may be empty) as a comment line after it.
/// \throws io::ParseError when `text` does not parse, io::IoError when the file cannot be written.
void write_manifest_text(const std::filesystem::path& path, const std::string& text, const std::string& comment = {});

/// Writes `model` as a self-contained manifest at `path`: every mesh as a binary VTP file
/// (Float64, so the round trip is exact) in the directory `<stem>_meshes` beside it, and
/// regions, landmarks, joints and muscles inline. Resolving the result gives `model` back
/// (with options.repair_meshes = false).
/// \throws io::IoError when a file cannot be written.
void export_manifest(const model::PatientModel& model, const std::filesystem::path& path);

}  // namespace msk::atlas
