#pragma once
/// \file The built-in phantom patient: the phantom atlas with a known non-uniform anatomy
/// (femur 15 % longer along its axis, pelvis 10 % narrower left–right), standing elsewhere
/// in the lab. The demo scales the phantom to it; the tests check the result against the truth.
#include <model/patient_model.hpp>
#include <scaling/patient_landmarks.hpp>

#include <Eigen/Geometry>

namespace msk::scaling {

/// The patient's true anatomy, as a map of atlas points (atlas frame, rest posture).
struct PhantomPatientTruth {
  Eigen::Vector3d pelvis_centre = Eigen::Vector3d::Zero();  ///< pelvis narrowing is about this point
  Eigen::Vector3d hip = Eigen::Vector3d::Zero();            ///< femur lengthening is about the hip centre
  Eigen::Vector3d pelvis_scale{1.0, 0.9, 1.0};
  Eigen::Vector3d femur_scale{1.0, 1.0, 1.15};
  /// Where the patient stood in the lab relative to the atlas frame.
  Eigen::Isometry3d lab = Eigen::Translation3d(1.2, -0.4, 0.05) * Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ());

  /// The true position (atlas frame) of atlas point `x` of `region` ("pelvis" or "femur_r").
  Eigen::Vector3d of(const std::string& region, const Eigen::Vector3d& x) const;
};

/// The truth for `phantom` (model::make_phantom_model()). \throws model::ModelError if it
/// lacks the pelvis region or the hip_r joint.
PhantomPatientTruth phantom_patient_truth(const model::PatientModel& phantom);

/// Every landmark of `phantom` as the lab would measure it on the patient (lab frame, m).
PatientLandmarks phantom_patient_landmarks(const model::PatientModel& phantom, const PhantomPatientTruth& truth);

}  // namespace msk::scaling
