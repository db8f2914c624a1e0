#pragma once
/// \file Where the motion source's frames come from: a TRC or C3D file, the phantom's walk,
/// or an OpenSim .mot played through a model (the phantom, an atlas manifest or a bundle).
#include <io/marker_trial.hpp>

#include <string>
#include <vector>

namespace msk::fusion::source {

/// The input of the motion source (the CLI's options).
struct InputOptions {
  std::string trc;                 ///< TRC marker file
  std::string c3d;                 ///< C3D marker file
  bool phantom = false;            ///< the phantom's walk; with `mot`: the phantom model
  std::string mot;                 ///< OpenSim .mot coordinates, played through the model
  std::string manifest;            ///< with `mot`: the model from an atlas manifest
  std::string data_root;           ///< the manifest's data root (empty: $MSK_DATA_ROOT, else beside the manifest)
  std::string bundle;              ///< with `mot`: the model from a bundle (.mskb)
  std::string osim;                ///< with `mot`: an OpenSim model, through its own kinematics and markers
  double noise_mm = 0;             ///< phantom walk: marker noise amplitude per coordinate (mm)
  int gap_every = 0;               ///< phantom walk: one marker missing every gap_every frames (0: none)
  int phantom_frames = 240;        ///< phantom walk: frames
  double phantom_rate_hz = 100.0;  ///< phantom walk: rate
  double mot_rate_hz = 0;          ///< .mot: rate override (0: from the times)
};

/// A trial ready to stream.
struct LoadedInput {
  io::MarkerTrial trial;
  /// Default subject: "phantom" (the phantom model's subject) for the phantom walk, the
  /// model's subject for a .mot, the file stem for TRC / C3D.
  std::string subject;
  std::string source;              ///< what MarkerSet.source says (file, "phantom walk", ...)
  std::vector<std::string> notes;  ///< reader warnings and how .mot columns mapped
};

/// Loads the input `options` name: exactly one of trc, c3d, phantom (walk) or mot; with mot
/// exactly one model source (phantom, manifest or bundle).
/// \throws std::invalid_argument on a wrong combination or a bad phantom option;
///   io::IoError / io::ParseError from the readers (naming the file); model::ModelError;
///   what markers_from_coordinates throws.
LoadedInput load_input(const InputOptions& options);

}  // namespace msk::fusion::source
