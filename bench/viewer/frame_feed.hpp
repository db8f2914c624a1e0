#pragma once
// Per-frame samples of a model as the pipeline publishes them, for the viewer benchmark: every
// region's pose, the hip coordinates, markers, and per muscle its lines of action, its surface
// (the rest surface with a travelling ripple, so the page has something to redraw) and a fibre
// set (arched fibres from the origin area to the insertion area), stamped at publication. The
// markers are the model's landmarks, moved with their regions.
#include <bus/participant.hpp>
#include <bus/writer.hpp>
#include <model/patient_model.hpp>
#include <wire/types.hpp>

#include <cstdint>
#include <string>

namespace bench {

/// Sizes of the synthetic part of a frame.
struct FeedOptions {
  uint32_t fibres_per_muscle = 0;  ///< 0: each muscle's fibre count in the model
  uint32_t fibre_segments = 0;     ///< 0: each muscle's segments in the model
};

class FrameFeed {
 public:
  /// The writers, on `participant`. \throws bus::BusError.
  FrameFeed(const bus::Participant& participant, const msk::model::PatientModel& model, FeedOptions options = {});

  /// Publishes frame `frame` (every topic), each sample stamped with the time it is written.
  void publish(uint64_t frame);
  /// Waits until the region pose, surface and fibre writers have `n` matched readers and the
  /// others one (the bridge reads every topic, the bench's peer reader those three).
  bool wait_for_readers(size_t n, std::chrono::milliseconds timeout) const;

 private:
  msk::wire::FrameHeader header(uint64_t frame) const;

  const msk::model::PatientModel& model_;
  FeedOptions options_;
  bus::Writer<msk::wire::RegionPoses> regions_;
  bus::Writer<msk::wire::JointCentres> joints_;
  bus::Writer<msk::wire::MarkerFrame> markers_;
  bus::Writer<msk::wire::LineOfActionPaths> lines_;
  bus::Writer<msk::wire::DeformedMesh> meshes_;
  bus::Writer<msk::wire::FibreSet> fibres_;
};

}  // namespace bench
