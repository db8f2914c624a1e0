#pragma once
/// \file The inputs of the fusion benchmark: a patient model, a marker trial and how the
/// trial's markers map onto the model's landmarks. The LHDL hip atlas scaled to the Vicon
/// walk's subject as the pipeline does (thin-plate spline on the mapped landmarks of the
/// first 10 frames and the regression hip centre; the unscaled atlas fits no frame within
/// the outlier threshold), markers mapped through atlas/lhdl_vicon_walking_mapping.csv and
/// the thigh cluster calibrated from the first 20 frames; the gait2392 subject's
/// OpenSim model with its walk (markers matched by name), and the phantom with its exact
/// walk, optionally with a swapped marker pair (the outlier path).
#include <fusion/marker_model.hpp>
#include <io/marker_trial.hpp>
#include <model/patient_model.hpp>

#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace bench {

/// One benchmark input.
struct FusionCase {
  std::string name;   ///< "lhdl_hip", "gait2392", "phantom", "phantom_swapped"
  std::string input;  ///< what it is, for the JSON lines
  msk::model::PatientModel model;
  msk::io::MarkerTrial trial;
  msk::fusion::MarkerModelOptions markers;
  std::string mapping;  ///< the CSV the assignments came from (empty: markers match by name)
  /// Technical clusters calibrated from the first 20 frames (region → markers).
  std::map<std::string, std::vector<std::string>> clusters;
  double target_us = 0;  ///< the issue's per-frame registration target (0: none)
  /// OpenSim's IK setup fusion solves the case with on the bus (empty: the patient model).
  std::string ik_setup;
};

/// The frames of a trial as the registrar takes them: one point and one flag per marker
/// (gaps as zero points flagged invalid).
struct FrameData {
  std::vector<std::vector<Eigen::Vector3d>> positions;
  std::vector<std::vector<uint8_t>> valid;
};
FrameData frame_data(const msk::io::MarkerTrial& trial);

/// The LHDL hip atlas (2 regions) scaled to the subject of vicon-walking/walking_1.c3d.
/// \throws what the manifest, C3D and mapping readers and the scaling throw.
FusionCase lhdl_case(const std::filesystem::path& data, const std::filesystem::path& repo);

/// The gait2392 subject01 model (12 bodies) and subject01_walk1.trc.
FusionCase gait2392_case(const std::filesystem::path& data);

/// The phantom and its walk of `frames` frames; with `swapped`, RASI and RTHU (a pelvis and
/// a thigh marker) trade places in every frame, so each region has one outlier.
FusionCase phantom_case(int frames, bool swapped);

}  // namespace bench
