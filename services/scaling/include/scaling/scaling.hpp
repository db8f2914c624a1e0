#pragma once
/// \file Scaling a generic atlas to a patient (seed 000 §3, seed 002, seed 004 §3.2.4): three
/// methods behind one call. Every part of the model moves consistently: meshes, landmarks
/// (motion landmarks too), attachment areas, line-of-action points, obstacles and joint
/// centres come out in the patient's anatomy, in the atlas's frame and rest posture.
#include <model/patient_model.hpp>
#include <scaling/patient_landmarks.hpp>

#include <functional>
#include <string>
#include <vector>

namespace msk::scaling {

enum class Method {
  marker_pair,        ///< per-region uniform scale from landmark-pair distances (OpenSim's)
  laplacian,          ///< all surfaces together, differential coordinates preserved (seed 000)
  thin_plate_spline,  ///< TPS warp with a bending penalty per point class (seed 002)
};

/// Parses "marker-pair", "laplacian" or "tps". \throws std::invalid_argument otherwise.
Method parse_method(const std::string& name);
/// The name parse_method accepts.
std::string to_string(Method method);

/// Weights of the Laplacian least-squares terms (the edge terms have weight 1).
struct LaplacianOptions {
  double landmark_weight = 1000.0;    ///< soft patient-landmark targets
  double attachment_weight = 1000.0;  ///< muscle attachment points stay on their bone
  double surface_weight = 10.0;       ///< inter-surface closest-point pairs keep their gaps
  bool inter_surface = true;          ///< add the inter-surface constraints at all
  double surface_gap_m = 0.004;       ///< surfaces closer than this are neighbours
  /// Attachment points farther than this from their bone (e.g. on a bone the atlas lacks) are
  /// not constrained, and are named in the report's warnings.
  double attachment_max_distance_m = 0.01;
  int surface_stride = 1;       ///< every k-th close vertex becomes a constraint
  double prior_weight = 1e-3;   ///< weak pull towards the per-region guide (keeps it SPD)
  int rotation_iterations = 2;  ///< local-rotation refinements (one back-substitution each)
  /// Solve on decimated copies and transfer to full resolution (seed 000's low/high path).
  bool multi_resolution = false;
  double decimation_ratio = 0.1;  ///< triangles kept on the low-resolution copies
  /// A prepared low-resolution atlas (decimate_atlas, e.g. stored as a bundle): the seed's
  /// pre-processing step done once, so a scaling run does not decimate. Not owned; may be null.
  const model::PatientModel* low_resolution = nullptr;
};

/// TPS bending penalties per point class (m; seed 002 used 0.02 for bone surfaces, 0.001 for
/// muscle and path points).
struct ThinPlateSplineOptions {
  double bone_lambda = 0.02;
  double muscle_lambda = 0.001;
  double point_lambda = 0.001;
};

/// How scale_model runs.
struct ScalingOptions {
  Method method = Method::laplacian;
  LaplacianOptions laplacian{};
  ThinPlateSplineOptions tps{};
  /// Pull of each region's guide affine towards its best similarity (0: plain affine fit;
  /// relative to the landmark spread). Keeps coplanar sets (four pelvis markers) from shearing.
  double affine_regularisation = 0.01;
  /// A patient landmark farther than this from where its region's guide affine puts it is
  /// reported as a warning (probably mislabelled or misplaced).
  double far_landmark_m = 0.02;
  /// Called with (stage, fraction done) while a long solve runs; may be empty.
  std::function<void(const std::string&, double)> progress;
  /// Checked between stages: returning true stops scale_model with ScalingCancelled.
  std::function<bool()> cancelled;
};

/// Thrown when ScalingOptions::cancelled returned true.
class ScalingCancelled : public std::runtime_error {
 public:
  ScalingCancelled() : std::runtime_error("scaling cancelled") {}
};

/// One patient landmark's fit.
struct LandmarkResidual {
  std::string name;
  double distance_m = 0;  ///< scaled atlas landmark to its (aligned) target
};

/// One muscle's change.
struct MuscleChange {
  std::string name;
  double volume_change_percent = 0;
  int64_t inside_bone_before = 0;     ///< vertices inside any bone in the atlas
  int64_t inside_bone_after = 0;      ///< ... and in the scaled model
  double attachment_drift_max_m = 0;  ///< attachment points' distance to the muscle, change
  double attachment_drift_mean_m = 0;
};

/// What scale_model did.
struct ScalingReport {
  Method method = Method::laplacian;
  std::vector<LandmarkResidual> landmarks;
  std::vector<MuscleChange> muscles;
  std::vector<std::string> warnings;  ///< named (landmark far from its bone, unused landmark...)
  double landmark_rms_m = 0;
  double landmark_max_m = 0;
  int64_t vertices = 0;           ///< vertices solved (low-resolution count on the multi-resolution path)
  int64_t constraints = 0;        ///< Laplacian constraint rows
  double seconds = 0;             ///< wall time of the scaling (targets to scaled model)
  double report_seconds = 0;      ///< wall time of measuring this report (penetration tests, drift)
  double decimation_seconds = 0;  ///< of which decimating the atlas (multi-resolution path)
  double peak_rss_mb = 0;         ///< process peak resident set after the run
};

struct ScalingResult {
  model::PatientModel model;
  ScalingReport report;
};

/// Scales `atlas` to `patient`: each patient landmark names an atlas landmark; per region the
/// patient landmarks are first rigidly aligned to the atlas's (children pinned at their joint
/// centre when a landmark sits there), so the result keeps the atlas's frame and rest posture.
/// The result's revision is atlas.revision + 1.
/// \throws std::invalid_argument naming the landmark or region for: a patient landmark with
///   no atlas counterpart, duplicated names, a non-finite position, a region with too few or
///   degenerate (collinear) landmarks to align; model::ModelError for an inconsistent atlas;
///   ScalingCancelled.
ScalingResult scale_model(const model::PatientModel& atlas, const PatientLandmarks& patient,
                          const ScalingOptions& options = {});

/// The atlas with every mesh decimated by edge collapse to `triangle_ratio` of its triangles
/// (the low-resolution model of the multi-resolution path; prepare it once and pass it as
/// LaplacianOptions::low_resolution). \throws std::invalid_argument for a bad ratio or mesh.
model::PatientModel decimate_atlas(const model::PatientModel& atlas, double triangle_ratio);

/// The report as readable text (mm, %, s, MB).
std::string to_text(const ScalingReport& report);

}  // namespace msk::scaling
