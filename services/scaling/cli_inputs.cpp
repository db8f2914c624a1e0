#include "cli_inputs.hpp"

#include <atlas/bundle.hpp>
#include <atlas/manifest.hpp>
#include <io/marker_file.hpp>
#include <model/phantom.hpp>
#include <scaling/phantom_patient.hpp>

#include <cstdio>
#include <stdexcept>

namespace msk::scaling::cli {

model::PatientModel load_atlas(const AtlasSource& s) {
  if (s.phantom) return model::make_phantom_model();
  if (s.file.extension() == ".mskb") return atlas::read_bundle(s.file);
  if (s.file.extension() == ".textproto" || s.file.extension() == ".txtpb")
    return atlas::resolve_manifest(s.file, {.data_root = s.data_root});
  throw std::invalid_argument("--atlas: '" + s.file.string() +
                              "' is neither a manifest (.textproto) nor a bundle (.mskb)");
}

namespace {

const PatientLandmark& need(const PatientLandmarks& p, const std::string& name) {
  const PatientLandmark* l = p.find(name);
  if (l == nullptr)
    throw std::invalid_argument("--hip-centre needs patient landmark '" + name + "' (" + p.source + ")");
  return *l;
}

void add_hip_centre(PatientLandmarks& p, const PatientSource& s) {
  const HipRegression method = s.hip_regression == "bell" ? HipRegression::bell1990 : HipRegression::harrington2007;
  if (s.hip_regression != "bell" && s.hip_regression != "harrington")
    throw std::invalid_argument("--hip-regression: '" + s.hip_regression + "' (harrington or bell)");
  const Eigen::Vector3d c =
      regression_hip_centre(need(p, "R_ASIS").position, need(p, "L_ASIS").position, need(p, "R_PSIS").position,
                            need(p, "L_PSIS").position, s.right_hip, method);
  p.landmarks.push_back({.name = s.hip_centre, .position = c, .kind = LandmarkKind::derived});
}

void add_sphere_centre(PatientLandmarks& p, const std::string& spec, double unit_m) {
  const auto eq = spec.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size())
    throw std::invalid_argument("--sphere-fit: '" + spec + "' is not NAME=points.csv");
  const PatientLandmarks points = read_landmarks_csv(spec.substr(eq + 1), unit_m);
  Eigen::Matrix<double, Eigen::Dynamic, 3> m(static_cast<Eigen::Index>(points.landmarks.size()), 3);
  for (size_t i = 0; i < points.landmarks.size(); ++i)
    m.row(static_cast<Eigen::Index>(i)) = points.landmarks[i].position.transpose();
  const SphereFit fit = fit_sphere(m);
  p.landmarks.push_back({.name = spec.substr(0, eq), .position = fit.centre, .kind = LandmarkKind::derived});
  std::printf("msk-scaling: %s = centre of a sphere fitted to %zu points of %s (radius %.1f mm, rms %.2f mm)\n",
              spec.substr(0, eq).c_str(), points.landmarks.size(), points.source.c_str(), fit.radius * 1e3,
              fit.rms_residual * 1e3);
}

}  // namespace

PatientLandmarks load_patient(const PatientSource& s, const model::PatientModel& atlas) {
  PatientLandmarks p;
  if (s.phantom_patient) {
    p = phantom_patient_landmarks(atlas, phantom_patient_truth(atlas));
  } else if (!s.landmarks.empty()) {
    const auto ext = s.landmarks.extension();
    p = ext == ".json" ? read_slicer_markups(s.landmarks) : read_landmarks_csv(s.landmarks, s.unit_m);
  } else if (!s.static_trial.empty()) {
    if (s.mapping.empty()) throw std::invalid_argument("--static-trial needs --mapping (marker,landmark CSV)");
    p = landmarks_from_static_trial(io::read_marker_file(s.static_trial), read_marker_mapping(s.mapping),
                                    {.first_frame = s.first_frame, .frame_count = s.frames});
  } else {
    throw std::invalid_argument(
        "give patient landmarks: --landmarks, --static-trial with --mapping, or --phantom-patient");
  }
  if (!s.hip_centre.empty()) add_hip_centre(p, s);
  for (const auto& spec : s.sphere_fits) add_sphere_centre(p, spec, s.unit_m);
  return p;
}

}  // namespace msk::scaling::cli
