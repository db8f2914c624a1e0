#include <model/errors.hpp>
#include <scaling/phantom_patient.hpp>

namespace msk::scaling {

Eigen::Vector3d PhantomPatientTruth::of(const std::string& region, const Eigen::Vector3d& x) const {
  const auto pelvis = [&](const Eigen::Vector3d& p) -> Eigen::Vector3d {
    return pelvis_centre + pelvis_scale.cwiseProduct(p - pelvis_centre);
  };
  if (region == "pelvis") return pelvis(x);
  return pelvis(hip) + femur_scale.cwiseProduct(x - hip);
}

PhantomPatientTruth phantom_patient_truth(const model::PatientModel& phantom) {
  const auto* pelvis = phantom.find_region("pelvis");
  const auto* hip = phantom.find_joint("hip_r");
  if (pelvis == nullptr || hip == nullptr || pelvis->landmarks.empty())
    throw model::ModelError("phantom patient: the model has no pelvis landmarks or no hip_r joint");
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& l : pelvis->landmarks) c += l.position;
  PhantomPatientTruth t;
  t.pelvis_centre = c / static_cast<double>(pelvis->landmarks.size());
  t.hip = hip->centre;
  return t;
}

PatientLandmarks phantom_patient_landmarks(const model::PatientModel& phantom, const PhantomPatientTruth& truth) {
  PatientLandmarks out{.source = "phantom patient"};
  for (const auto& r : phantom.regions)
    for (const auto& l : r.landmarks) {
      if (out.find(l.name) != nullptr) continue;  // the hip centre sits in both regions
      out.landmarks.push_back({.name = l.name, .position = truth.lab * truth.of(r.name, l.position)});
    }
  return out;
}

}  // namespace msk::scaling
