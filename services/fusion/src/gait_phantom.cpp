#include <fusion/gait_phantom.hpp>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace msk::fusion {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Leg {
  Eigen::Vector3d hip, knee, ankle, toe;  // relative to the pelvis point
};

Leg leg_pose(const GaitPhantomOptions& o, double side_y, double hip, double knee) {
  Leg l;
  l.hip = {0, side_y, 0};
  l.knee = l.hip + o.thigh_m * Eigen::Vector3d(std::sin(hip), 0, -std::cos(hip));
  l.ankle = l.knee + o.shank_m * Eigen::Vector3d(std::sin(hip - knee), 0, -std::cos(hip - knee));
  l.toe = l.ankle + Eigen::Vector3d(o.foot_m, 0, 0);
  return l;
}

}  // namespace

std::vector<double> scaled_gait_lengths(const GaitPhantomOptions& o, double scale) {
  const double h = 0.5 * o.hip_width_m;
  return {0,         h * scale,         o.thigh_m * scale, o.shank_m * scale, o.foot_m * scale,
          h * scale, o.thigh_m * scale, o.shank_m * scale, o.foot_m * scale};
}

GaitPhantom make_gait_phantom(const GaitPhantomOptions& o) {
  if (!(o.thigh_m > 0 && o.shank_m > 0 && o.foot_m > 0 && o.hip_width_m > 0 && o.rate_hz > 0 && o.frames > 0))
    throw std::invalid_argument("gait phantom: lengths, rate and frames must be positive");
  GaitPhantom g;
  g.skeleton.points = {"pelvis", "hip_r", "knee_r", "ankle_r", "toe_r", "hip_l", "knee_l", "ankle_l", "toe_l"};
  g.skeleton.parent = {-1, 0, 1, 2, 3, 0, 5, 6, 7};
  g.rate_hz = o.rate_hz;
  const double w = 2 * std::numbers::pi * o.stride_hz;
  double pelvis_x = 0;
  double last_stance_x = 0;
  int last_stance = -1;
  for (int f = 0; f < o.frames; ++f) {
    const double t = f / o.rate_hz;
    std::array<Leg, 2> legs;
    std::array<bool, 2> stance{};
    std::array<double, 2> hips{}, knees{};
    for (int side = 0; side < 2; ++side) {
      const double phase = w * t + (side == 0 ? 0.0 : std::numbers::pi);
      hips[side] = o.hip_amplitude_deg * kDeg * std::sin(phase);
      // Stance while the thigh swings back (flexion decreasing); the swing knee bends.
      stance[side] = std::cos(phase) < 0;
      const double c = std::max(0.0, std::cos(phase));
      knees[side] = (5 + 55 * c * c) * kDeg;
      legs[side] = leg_pose(o, side == 0 ? -0.5 * o.hip_width_m : 0.5 * o.hip_width_m, hips[side], knees[side]);
    }
    const int s = stance[0] ? 0 : 1;
    // The stance ankle stays put: the pelvis moves by minus its relative displacement.
    if (s == last_stance) pelvis_x -= legs[s].ankle.x() - last_stance_x;
    last_stance = s;
    last_stance_x = legs[s].ankle.x();
    const Eigen::Vector3d pelvis(pelvis_x, 0, o.ankle_height_m - legs[s].ankle.z());
    g.points.push_back({pelvis, pelvis + legs[0].hip, pelvis + legs[0].knee, pelvis + legs[0].ankle,
                        pelvis + legs[0].toe, pelvis + legs[1].hip, pelvis + legs[1].knee, pelvis + legs[1].ankle,
                        pelvis + legs[1].toe});
    g.stance.push_back(stance);
    g.hip_flexion.push_back(hips);
    g.knee_flexion.push_back(knees);
  }
  return g;
}

std::array<double, 4> gait_angles(std::span<const Eigen::Vector3d> p) {
  auto sagittal = [](const Eigen::Vector3d& v) { return std::atan2(v.x(), -v.z()); };
  std::array<double, 4> a{};
  for (int side = 0; side < 2; ++side) {
    const size_t hip = side == 0 ? 1 : 5;
    const Eigen::Vector3d thigh = p[hip + 1] - p[hip], shank = p[hip + 2] - p[hip + 1];
    a[static_cast<size_t>(2 * side)] = sagittal(thigh);
    a[static_cast<size_t>(2 * side + 1)] = sagittal(thigh) - sagittal(shank);
  }
  return a;
}

}  // namespace msk::fusion
