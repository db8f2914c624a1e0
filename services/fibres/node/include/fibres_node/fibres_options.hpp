#pragma once
// Settings of the fibres node, and how they turn into one muscle's decomposition options.
#include <fibres/decomposition.hpp>

#include <model/muscle_share.hpp>
#include <model/patient_model.hpp>
#include <runtime/failover.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace msk::fibres {

/// How the fibres follow the motion at each frame.
enum class FibreMode {
  /// Re-evaluated on each deformed muscle surface (muscle/mesh) through the decomposition's
  /// surface binding.
  embedded,
  /// Two-bone blending of the rest fibres by the origin and insertion region motions
  /// (motion/regions), with seed 001's per-muscle parameter.
  kinematic,
};

/// The lower-case name of `mode` ("embedded", "kinematic").
const char* to_string(FibreMode mode);

/// The mode named `name` (as to_string spells it).
/// \throws std::invalid_argument naming `name` when it is neither.
FibreMode parse_fibre_mode(std::string_view name);

/// Settings of the node. Built with designated initialisers; every member has a default.
struct FibresNodeOptions {
  std::string model_subject;  ///< patient model to follow (empty: the first announced)
  FibreMode mode = FibreMode::embedded;
  int fibres = 0;    ///< N fibres per muscle; 0: each muscle's fibre_count
  int segments = 0;  ///< M segments per fibre; 0: each muscle's fibre_segments
  /// The template of every muscle; empty: each muscle's fibre_template.
  std::optional<TemplateKind> template_kind;
  /// Decomposition settings other than N, M and the template kind (whose values here are
  /// ignored).
  DecompositionOptions decomposition{};
  int32_t stream_depth = 64;  ///< keep-last depth of the input and output streams
  /// When set, every fibre set is also written as DIR/<muscle>/<frame>.vtp (polylines with the
  /// lengths and strains), and FibresNode::finish_series() writes DIR/<muscle>.pvd.
  std::optional<std::filesystem::path> vtp_dir;
  double series_rate_hz = 100;  ///< input frame rate, for the .pvd time steps (frame index / rate)
  /// The muscles this replica decomposes and publishes (the others are another shard's).
  model::MuscleShare share;
  runtime::ReplicaOptions replica;  ///< failover group, frame file
};

/// The template kind standing for the model's `kind`.
TemplateKind template_kind(model::FibreTemplate kind);

/// The decomposition options of `muscle` under `options`: N, M and the template from the
/// options where set (non-zero), else from the muscle.
/// \throws std::invalid_argument naming the muscle when N or M does not fit an int (hostile
///   counts are never cast); decompose() checks the ranges itself.
DecompositionOptions decomposition_options(const model::Muscle& muscle, const FibresNodeOptions& options);

}  // namespace msk::fibres
