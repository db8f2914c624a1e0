#pragma once
/// \file Patient landmarks: the patient-space positions of atlas landmarks, from a CSV file,
/// a 3D Slicer markups file (.mrk.json), or the averaged frames of a static trial (TRC/C3D)
/// with a marker → landmark mapping; plus derived points (sphere-fit centres, regression hip
/// centres). Units: metres.
#include <io/marker_trial.hpp>

#include <Eigen/Core>

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace msk::scaling {

/// How a patient landmark relates to its atlas landmark.
enum class LandmarkKind {
  bony,     ///< a point on (or in) the bone: the atlas landmark itself
  derived,  ///< computed (sphere fit, regression): the atlas landmark itself
  skin,     ///< a skin marker `skin_offset_m` outside the bony atlas landmark, along the bone's outward normal
};

/// The patient-space position of the atlas landmark `name`.
struct PatientLandmark {
  std::string name;                                    ///< atlas landmark name
  Eigen::Vector3d position = Eigen::Vector3d::Zero();  ///< patient space (m)
  LandmarkKind kind = LandmarkKind::bony;
  double skin_offset_m = 0;  ///< for kind == skin: marker centre to bone surface (m)
  double weight = 1;         ///< relative weight of the landmark in the fit (> 0)
};

/// A set of patient landmarks and where it came from.
struct PatientLandmarks {
  std::vector<PatientLandmark> landmarks;
  std::string source;  ///< file or topic, for reports and errors

  /// The landmark named `name`, or nullptr.
  const PatientLandmark* find(const std::string& name) const;
};

/// Reads landmarks from a CSV file with a header line naming the columns
/// `name,x,y,z` and optionally `kind` (bony|derived|skin), `offset` and `weight`;
/// `#` lines are comments; coordinates in `unit_m` metres per unit (0.001 for mm).
/// \throws io::IoError (unreadable), io::ParseError naming the file and line (missing column,
///   non-numeric or non-finite value, unknown kind, duplicate name, weight <= 0).
PatientLandmarks read_landmarks_csv(const std::filesystem::path& path, double unit_m = 1.0);

/// Reads the control points of a 3D Slicer markups file (.mrk.json, "markups" array, each
/// with "controlPoints" holding "label" and "position"; coordinateUnits "mm" or "m"; LPS
/// coordinate systems are converted to RAS as Slicer does: x and y negated).
/// \throws io::IoError, io::ParseError naming the file (bad JSON, missing fields,
///   non-finite positions, duplicate labels).
PatientLandmarks read_slicer_markups(const std::filesystem::path& path);

/// A marker of a static trial standing for an atlas landmark.
struct MarkerMapping {
  std::string marker;    ///< marker name in the trial
  std::string landmark;  ///< atlas landmark name
  LandmarkKind kind = LandmarkKind::skin;
  double skin_offset_m = 0.0;  ///< e.g. marker radius + soft tissue (m)
  double weight = 1.0;
};

/// Which frames of a static trial are averaged.
struct StaticTrialOptions {
  int64_t first_frame = 0;  ///< row index of the first frame averaged
  int64_t frame_count = 0;  ///< rows averaged (0: all from first_frame on)
  /// A marker must be valid in at least this fraction of the averaged frames.
  double min_valid_fraction = 0.5;
};

/// The mean position of each mapped marker over the chosen frames (gaps skipped).
/// \throws std::invalid_argument naming the trial and marker when a mapped marker is absent
///   from the trial or valid in too few frames, or when the frame range is empty/out of range.
PatientLandmarks landmarks_from_static_trial(const io::MarkerTrial& trial, const std::vector<MarkerMapping>& mapping,
                                             const StaticTrialOptions& options = {});

/// Reads a mapping CSV: header `marker,landmark` and optional `kind`, `offset_mm`, `weight`.
/// \throws io::IoError, io::ParseError naming the file and line.
std::vector<MarkerMapping> read_marker_mapping(const std::filesystem::path& path);

/// A sphere fitted to points (linear least squares on |p|² = 2 c·p + k, then refined by
/// Gauss–Newton on the geometric distance).
struct SphereFit {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  double radius = 0;
  double rms_residual = 0;  ///< RMS of |p - c| - r (m)
};

/// Fits a sphere to `points` (one per row, ≥ 4, not coplanar).
/// \throws std::invalid_argument for fewer than 4 points, non-finite values, or points
///   (nearly) coplanar so that no unique sphere exists.
SphereFit fit_sphere(const Eigen::Matrix<double, Eigen::Dynamic, 3>& points);

/// Hip joint centre regressions from the four pelvis markers.
enum class HipRegression {
  harrington2007,  ///< Harrington et al. 2007 (pelvic width and depth)
  bell1990,        ///< Bell et al. 1990 (pelvic width)
};

/// The right or left hip joint centre estimated from the ASIS and PSIS marker positions
/// (patient space, m), in the same space. The pelvis frame is built from the markers: origin
/// mid-ASIS, z towards the right ASIS, x anterior (perpendicular to z in the ASIS–mid-PSIS
/// plane), y up.
/// \throws std::invalid_argument for non-finite or degenerate (coincident, collinear) markers.
Eigen::Vector3d regression_hip_centre(const Eigen::Vector3d& right_asis, const Eigen::Vector3d& left_asis,
                                      const Eigen::Vector3d& right_psis, const Eigen::Vector3d& left_psis,
                                      bool right_side, HipRegression method = HipRegression::harrington2007);

}  // namespace msk::scaling
