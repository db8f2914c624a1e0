#pragma once
/// \file Per-frame region registration (seed 000 §4): each region's tracked markers are
/// fitted rigidly to the observed markers (closed form, weighted), outliers (swapped or
/// ghost markers) are rejected by consensus over marker triples, a region short of markers
/// falls back on its parent's joint centre as a virtual marker, and a region that cannot be
/// solved is flagged and keeps its last pose relative to its parent. Never a NaN pose.
#include <fusion/marker_model.hpp>
#include <fusion/rigid_fit.hpp>
#include <model/patient_model.hpp>

#include <span>
#include <string>
#include <vector>

namespace msk::fusion {

/// How a region's pose was obtained at a frame.
enum class PoseQuality {
  good,      ///< every valid marker agrees (max residual within the outlier threshold)
  degraded,  ///< solved after rejecting markers or with the joint-centre fallback
  unsolved,  ///< fewer than three usable, non-collinear points: last relative pose kept
};

/// Registration settings.
struct RegistrationOptions {
  /// A marker farther than this from its fitted position is an outlier (m).
  double outlier_threshold_m = 0.015;
  /// Points closer to a line than this RMS distance cannot fix a rotation (m).
  double min_spread_m = 0.005;
  /// When a child region has too few agreeing markers, its joint centre as placed by the
  /// already-solved parent joins the fit as a virtual marker.
  bool joint_centre_fallback = true;
  double joint_centre_weight = 1.0;
  /// Above this many valid markers, outliers are removed one at a time (worst first)
  /// instead of by exhaustive consensus over triples.
  int max_consensus_markers = 10;
};

/// One region's pose at one frame.
struct RegionEstimate {
  std::string region;
  model::Pose motion;         ///< rest-pose model frame → current (lab) frame
  double residual_rms = 0;    ///< weighted RMS of the markers used (m); 0 when unsolved
  uint32_t markers_used = 0;  ///< real markers in the final fit (virtual points excluded)
  uint32_t markers_rejected = 0;
  bool used_joint_centre = false;
  PoseQuality quality = PoseQuality::unsolved;
};

/// The registration solver: binds a marker model to the order of a marker stream once, then
/// solves every frame. Regions are solved parents first.
class FrameRegistrar {
 public:
  /// \throws std::invalid_argument when a tracked marker is not in `stream_markers`, a
  ///   region of `markers` is not in `model`, or a region's parent is missing.
  FrameRegistrar(const model::PatientModel& model, const MarkerModel& markers,
                 std::span<const std::string> stream_markers, const RegistrationOptions& options = {});

  /// Solves one frame. `positions` holds one point per stream marker (m, lab frame) and
  /// `valid` one flag per marker (non-zero: measured); invalid or non-finite positions are
  /// ignored. Returns one estimate per model region, in model order.
  /// \throws std::invalid_argument when the spans do not match the stream's marker count.
  const std::vector<RegionEstimate>& solve(std::span<const Eigen::Vector3d> positions, std::span<const uint8_t> valid);

  /// The estimates of the last solved frame.
  const std::vector<RegionEstimate>& last() const { return estimates_; }
  /// Forgets the previous frame (the next unsolved region starts from its rest pose).
  void reset();
  size_t marker_count() const { return stream_size_; }

 private:
  struct Binding {
    size_t region = 0;                 ///< model region index
    int parent = -1;                   ///< model region index of the parent, -1 for a root
    std::vector<size_t> stream_index;  ///< per tracked marker
    std::vector<Eigen::Vector3d> rest;
    std::vector<double> weight;
    bool has_joint = false;
    Eigen::Vector3d joint_centre = Eigen::Vector3d::Zero();
  };
  void solve_region(const Binding& b, std::span<const Eigen::Vector3d> positions, std::span<const uint8_t> valid);
  bool robust_fit(const Binding& b, RegionEstimate& e);
  void hold_previous(const Binding& b, RegionEstimate& e);

  RegistrationOptions options_;
  size_t stream_size_ = 0;
  std::vector<Binding> order_;  ///< parents before children
  std::vector<RegionEstimate> estimates_, previous_;
  // Scratch of the region being solved (kept to avoid per-frame allocation).
  std::vector<Eigen::Vector3d> rest_, seen_;
  std::vector<double> w_;
  std::vector<int> source_;  ///< tracked-marker index, -1 for the virtual joint point
};

/// The text name of a quality ("good", "degraded", "unsolved").
const char* to_string(PoseQuality q);

}  // namespace msk::fusion
