#pragma once
// The deployment msk-analyze runs: a pipeline (a deployment file of the lab's, or one made from
// a model) with its live-only services taken out (viewer, source, recorder), every stream
// lossless, and two services added: a recorder of the outputs the results are made from, and
// the trial as the source, started once everything else is ready.
#include <msk/deploy.pb.h>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace msk::analysis::cli {

/// Where the trial's frames come from.
struct TrialSource {
  std::filesystem::path file;  ///< a .c3d or .trc file, or an MCAP recording of the markers
  bool phantom_walk = false;   ///< instead, the phantom's built-in walk
  uint64_t frames = 0;         ///< only the first this many frames (0: all)
};

/// What the pipeline is made of when no deployment file is given.
struct ModelPipeline {
  std::string model;                     ///< a bundle, manifest or .osim file, or "phantom"
  std::string data_root;                 ///< a manifest's data root (empty: the launcher's ${data})
  std::vector<std::string> fusion_args;  ///< extra msk-fusion arguments (e.g. --mapping F)
};

/// Whether the pipeline made from `pipeline` has lines of action only: an OpenSim model has no
/// muscle surfaces to deform or decompose.
bool lines_only(const ModelPipeline& pipeline);

/// The topics the results are made from, recorded.
const std::vector<std::string>& recorded_topics();

/// A pipeline of one host: the model published (msk-model publish, or the phantom scaled by
/// msk-scaling), msk-fusion, msk-wrapping and msk-fibres; for an OpenSim model (lines of action,
/// no muscle surfaces) msk-wrapping without deformation and no msk-fibres.
deploy::proto::Deployment model_pipeline(const ModelPipeline& pipeline);

/// `pipeline` made into the analysis run: viewers, sources and recorders removed (and from
/// every `after`), bus.stream_mode lossless, domain set when `domain` >= 0, and the services
/// "analysis-recorder" (msk-bag record of recorded_topics() into `recording`, named
/// "analysis") and "analysis-source" (the trial, as fast as the pipeline takes it) added on
/// host `host` (empty: the first host).
/// A recording (.mcap) is played by msk-bag (its motion/marker_set and motion/markers, as fast as
/// the pipeline takes them).
/// \throws std::invalid_argument for a trial file that is not .c3d, .trc or .mcap, a recording
///   with `frames`, or a host the deployment lacks.
deploy::proto::Deployment analysis_deployment(deploy::proto::Deployment pipeline, const TrialSource& trial,
                                              const std::filesystem::path& recording, int domain,
                                              const std::string& host);

/// Whether a service of `d` deforms muscle surfaces (an msk-wrapping without --no-deform).
bool deforms_surfaces(const deploy::proto::Deployment& d);

/// `d` with its paths made absolute: ${deploy} in arguments replaced by `deploy_dir`, and the
/// vendor configs (the bus's and each service's) relative to it, so the file written elsewhere
/// (and read by every host's launcher) means what it meant beside the original.
deploy::proto::Deployment anchored(deploy::proto::Deployment d, const std::filesystem::path& deploy_dir);

/// Reads a deployment file as protobuf text. \throws std::runtime_error naming the file.
deploy::proto::Deployment read_deployment_text(const std::filesystem::path& file);

/// Writes `d` as protobuf text to `file`. \throws std::runtime_error naming the file.
void write_deployment_text(const std::filesystem::path& file, const deploy::proto::Deployment& d);

}  // namespace msk::analysis::cli
