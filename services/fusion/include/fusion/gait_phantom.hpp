#pragma once
/// \file A synthetic walking skeleton with exact foot contacts: the retargeting phantom.
/// Nine points (pelvis, and hip, knee, ankle, toe of each leg), sagittal-plane leg angles
/// (the phantom's 25° hip flexion amplitude, a stance knee of 5°, a swing knee up to 60°,
/// flat feet) and a pelvis placed so that the stance foot stays exactly where it touched
/// down. Without ankle plantarflexion the swing ankle passes up to 5 cm below the stance
/// ankle late in swing (it stays above the floor). Frame: +x walking direction, +y left, +z up, floor at z = 0.
#include <fusion/retargeting.hpp>

#include <array>
#include <span>
#include <vector>

namespace msk::fusion {

/// Body proportions and timing of the phantom walk.
struct GaitPhantomOptions {
  double thigh_m = 0.46;
  double shank_m = 0.45;
  double foot_m = 0.20;
  double hip_width_m = 0.18;
  double ankle_height_m = 0.08;  ///< ankle above the floor in stance
  double rate_hz = 100;
  int frames = 300;
  double stride_hz = 0.9;
  double hip_amplitude_deg = 25;
};

/// The walk: points per frame and which foot is in stance.
struct GaitPhantom {
  Skeleton skeleton;  ///< pelvis, hip_r, knee_r, ankle_r, toe_r, hip_l, knee_l, ankle_l, toe_l
  double rate_hz = 0;
  std::vector<std::vector<Eigen::Vector3d>> points;  ///< [frame][point], m
  std::vector<std::array<bool, 2>> stance;           ///< [frame]{right, left}
  std::vector<std::array<double, 2>> hip_flexion;    ///< rad, [frame]{right, left}
  std::vector<std::array<double, 2>> knee_flexion;   ///< rad
};

/// Generates the walk.
/// \throws std::invalid_argument for non-positive lengths, rate or frame count.
GaitPhantom make_gait_phantom(const GaitPhantomOptions& options = {});

/// The target lengths of `skeleton` scaled uniformly from the phantom's (a shorter or taller
/// subject of the same build).
std::vector<double> scaled_gait_lengths(const GaitPhantomOptions& options, double scale);

/// Sagittal hip flexion and knee flexion (rad) of each leg in a pose of the gait skeleton:
/// hip from the thigh's angle to the downward vertical in the x–z plane, knee from the angle
/// between thigh and shank.
std::array<double, 4> gait_angles(std::span<const Eigen::Vector3d> points);

}  // namespace msk::fusion
