#pragma once
/// \file The built-in phantom: a synthetic right hip (pelvis, femur, ball-and-socket hip,
/// three spindle muscles attached to the bones, one wrapping obstacle, skin markers on both
/// segments) and a walking-like trial with known ground-truth poses. Deterministic: the
/// embedded default of the demo and the ground truth of tests.
#include <model/patient_model.hpp>

#include <string>
#include <vector>

namespace msk::model {

/// Mesh resolution and identity of the phantom model.
struct PhantomOptions {
  std::string subject = "phantom";
  uint32_t revision = 1;
  int bone_rings = 24;      ///< rings of the bone surfaces
  int bone_segments = 32;
  int muscle_rings = 16;
  int muscle_segments = 20;
};

/// The phantom model. Frame: +x anterior, +y left, +z superior, metres.
PatientModel make_phantom_model(const PhantomOptions& options = {});

/// Walking-like motion of the phantom.
struct PhantomMotionOptions {
  double rate_hz = 100.0;
  int frames = 240;
  double stride_hz = 0.9;       ///< strides per second
  double walking_speed = 1.2;   ///< m/s along +x
  double marker_noise_m = 0.0;  ///< deterministic pseudo-random noise amplitude per coordinate
  int gap_every = 0;            ///< when > 0, marker (frame % markers) is invalid every gap_every frames
};

/// A marker trial with the poses that produced it.
struct PhantomTrial {
  std::vector<std::string> marker_names;
  std::vector<std::string> marker_regions;  ///< region of each marker
  double rate_hz = 0;
  std::vector<double> times_s;
  /// positions[frame][marker] in metres, model (lab) frame.
  std::vector<std::vector<Eigen::Vector3d>> positions;
  std::vector<std::vector<bool>> valid;
  /// Ground truth: region motion (rest pose -> current) per frame, by region name order of `regions`.
  std::vector<std::string> regions;
  std::vector<std::vector<Pose>> region_motion;
  /// Hip coordinates per frame (flexion, adduction, rotation), radians.
  std::vector<std::vector<double>> hip_coordinates;
};

/// Generates the phantom's walking trial for `model` (made by make_phantom_model).
/// \throws std::invalid_argument when the model lacks the phantom's regions or joint.
PhantomTrial make_phantom_trial(const PatientModel& model, const PhantomMotionOptions& options = {});

}  // namespace msk::model
