#pragma once
// Where msk-scaling gets its atlas and patient landmarks from.
#include <model/patient_model.hpp>
#include <scaling/patient_landmarks.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace msk::scaling::cli {

struct AtlasSource {
  std::filesystem::path file;  ///< .textproto manifest or .mskb bundle
  bool phantom = false;
  std::filesystem::path data_root;
};

/// \throws io::IoError, io::ParseError, model::ModelError, std::invalid_argument.
model::PatientModel load_atlas(const AtlasSource& source);

struct PatientSource {
  std::filesystem::path landmarks;     ///< .csv or .mrk.json
  double unit_m = 1.0;                 ///< CSV coordinates: metres per unit
  std::filesystem::path static_trial;  ///< .c3d or .trc
  std::filesystem::path mapping;       ///< marker → landmark CSV for the static trial
  int64_t first_frame = 0;
  int64_t frames = 0;
  bool phantom_patient = false;
  /// When set: add this atlas landmark as the regression hip centre of the pelvis landmarks.
  std::string hip_centre;
  std::string hip_regression = "harrington";
  /// "NAME=points.csv": add atlas landmark NAME as the centre of a sphere fitted to the
  /// points of the CSV (e.g. the femoral head centre from points on the head), same unit_m.
  std::vector<std::string> sphere_fits;
  bool right_hip = true;
};

/// \throws io::IoError, io::ParseError, std::invalid_argument naming what is missing.
PatientLandmarks load_patient(const PatientSource& source, const model::PatientModel& atlas);

}  // namespace msk::scaling::cli
