#include <model/kinematics.hpp>
#include <model/phantom.hpp>

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace msk::model {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

/// Deterministic noise in [-1, 1] from integers (a hash, so runs are reproducible).
double noise(uint64_t a, uint64_t b) {
  uint64_t x = a * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull);
  x ^= x >> 31;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 27;
  return static_cast<double>(x % 2000001) / 1000000.0 - 1.0;
}

/// The pelvis motion at time t: forward walking, vertical bob, small tilt, list and rotation
/// about the pelvis centre.
Pose pelvis_motion(double t, const PhantomMotionOptions& o, const Eigen::Vector3d& centre) {
  const double w = 2 * std::numbers::pi * o.stride_hz;
  const Eigen::Quaterniond r = Eigen::AngleAxisd(4 * kDeg * std::sin(w * t), Eigen::Vector3d::UnitZ()) *
                               Eigen::AngleAxisd(3 * kDeg * std::sin(w * t + 1.5), Eigen::Vector3d::UnitX()) *
                               Eigen::AngleAxisd(2 * kDeg * std::sin(2 * w * t), Eigen::Vector3d::UnitY());
  const Eigen::Vector3d travel(o.walking_speed * t, 0.0, 0.01 * std::sin(2 * w * t));
  return {r, centre + travel - r * centre};
}

}  // namespace

PhantomTrial make_phantom_trial(const PatientModel& model, const PhantomMotionOptions& o) {
  const Region* pelvis = model.find_region("pelvis");
  const Region* femur = model.find_region("femur_r");
  const Joint* hip = model.find_joint("hip_r");
  const MeshPart* pelvis_mesh = model.find_mesh("pelvis");
  if (!pelvis || !femur || !hip || !pelvis_mesh || hip->coordinates.size() != 3)
    throw std::invalid_argument("make_phantom_trial: the model is not the phantom (pelvis, femur_r, hip_r)");
  if (o.rate_hz <= 0 || o.frames <= 0) throw std::invalid_argument("make_phantom_trial: rate and frames must be > 0");
  const Eigen::Vector3d centre = pelvis_mesh->mesh.vertices.colwise().mean().transpose();

  PhantomTrial trial{.rate_hz = o.rate_hz, .regions = {"pelvis", "femur_r"}};
  for (const Region* r : {pelvis, femur})
    for (const Landmark& l : r->landmarks)
      if (l.motion_landmark) {
        trial.marker_names.push_back(l.name);
        trial.marker_regions.push_back(r->name);
      }
  const double w = 2 * std::numbers::pi * o.stride_hz;
  for (int f = 0; f < o.frames; ++f) {
    const double t = f / o.rate_hz;
    const std::vector<double> q{(10 + 25 * std::sin(w * t)) * kDeg, 4 * kDeg * std::sin(w * t + 1.0),
                                5 * kDeg * std::sin(w * t + 2.0)};
    const Pose pelvis_pose = pelvis_motion(t, o, centre);
    const Pose femur_pose = pelvis_pose * joint_motion(*hip, q);
    trial.times_s.push_back(t);
    trial.hip_coordinates.push_back(q);
    trial.region_motion.push_back({pelvis_pose, femur_pose});
    std::vector<Eigen::Vector3d> positions;
    std::vector<bool> valid;
    size_t m = 0;
    for (const Region* r : {pelvis, femur}) {
      const Pose& pose = r == pelvis ? pelvis_pose : femur_pose;
      for (const Landmark& l : r->landmarks) {
        if (!l.motion_landmark) continue;
        Eigen::Vector3d p = pose * l.position;
        for (int k = 0; k < 3; ++k) p[k] += o.marker_noise_m * noise(static_cast<uint64_t>(f) * 3 + k, m);
        positions.push_back(p);
        valid.push_back(!(o.gap_every > 0 && f % o.gap_every == 0 &&
                          m == static_cast<size_t>(f / o.gap_every) % trial.marker_names.size()));
        ++m;
      }
    }
    trial.positions.push_back(std::move(positions));
    trial.valid.push_back(std::move(valid));
  }
  return trial;
}

}  // namespace msk::model
