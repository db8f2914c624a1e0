#pragma once
/// \file Calibration of technical marker clusters (e.g. a thigh cluster) from a static trial
/// or the first frames of a motion: at each calibration frame the region's pose is found
/// from its anatomical markers (and, through the joint-centre fallback, the joint centre the
/// parent places), and every cluster marker is expressed in the region's rest-pose frame.
/// The region can then be tracked by its cluster alone.
#include <fusion/marker_model.hpp>
#include <fusion/registration.hpp>
#include <io/marker_trial.hpp>
#include <model/patient_model.hpp>

#include <map>
#include <string>
#include <vector>

namespace msk::fusion {

/// What to calibrate and from which frames.
struct CalibrationOptions {
  /// Technical markers per region: region name → marker names of the trial.
  std::map<std::string, std::vector<std::string>> clusters;
  int64_t first_frame = 0;   ///< first row of the trial used
  int64_t frame_count = 20;  ///< rows used (0: all from first_frame)
  double cluster_weight = 1.0;
  /// Settings of the anatomical registration at the calibration frames (the joint-centre
  /// fallback lets a femur with two condyle markers be placed).
  RegistrationOptions registration;
};

/// What the calibration found, per calibrated region.
struct ClusterCalibration {
  std::string region;
  int frames_used = 0;               ///< frames where the region's anatomical pose was solved
  double anatomical_rms = 0;         ///< mean residual RMS of the anatomical fits (m)
  bool used_joint_centre = false;    ///< the joint centre was one of the anatomical points
  std::vector<std::string> markers;  ///< cluster markers added
  std::vector<double> spread_m;      ///< per marker: RMS scatter of its calibrated position (m)
};

/// The result: the marker model extended by the clusters, and the per-region figures.
struct CalibrationResult {
  MarkerModel markers;
  std::vector<ClusterCalibration> regions;
};

/// Calibrates the clusters of `options` against `trial` (a static trial, or a motion whose
/// first frames are used) and returns `anatomical` plus the cluster markers.
/// \throws std::invalid_argument naming the region or marker when a cluster marker is not in
///   the trial, is valid in none of the frames where its region was solved, a region is not
///   in the model, or the frame range is empty or out of range.
CalibrationResult calibrate_clusters(const model::PatientModel& model, const MarkerModel& anatomical,
                                     const io::MarkerTrial& trial, const CalibrationOptions& options);

}  // namespace msk::fusion
