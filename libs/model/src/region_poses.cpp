// motion/regions samples as region motions.
#include <model/region_poses.hpp>

#include <cmath>
#include <limits>

namespace msk::model {
namespace {

constexpr double kMinQuaternionNorm = 1e-9;

}  // namespace

SampleMotions sample_motions(const PatientModel& model, const msk::wire::RegionPoses& sample) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  SampleMotions out;
  out.motions.assign(model.regions.size(), Pose{.translation = Eigen::Vector3d::Constant(nan)});
  for (size_t i = 0; i < model.regions.size(); ++i) {
    bool found = false;
    for (const auto& p : sample.poses) {
      if (p.region != model.regions[i].name) continue;
      const auto& q = p.transform.q;
      const auto& t = p.transform.t;
      const Eigen::Quaterniond rotation(q[0], q[1], q[2], q[3]);
      const double norm = rotation.norm();
      // A zero quaternion would read as the identity: it is no rotation, so the motion is unusable.
      const bool usable = std::isfinite(norm) && norm > kMinQuaternionNorm;
      out.motions[i] = {usable ? rotation.normalized() : Eigen::Quaterniond::Identity(),
                        usable ? Eigen::Vector3d(t[0], t[1], t[2]) : Eigen::Vector3d::Constant(nan)};
      found = true;
    }
    if (!found) out.missing.push_back(model.regions[i].name);
  }
  return out;
}

std::string join_names(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

}  // namespace msk::model
