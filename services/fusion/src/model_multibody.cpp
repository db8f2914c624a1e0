// A patient model as an OpenSim model for inverse kinematics (inverse_kinematics_mode.hpp).
#include <fusion/inverse_kinematics_mode.hpp>

#include <io/ik_setup.hpp>
#include <io/mot.hpp>
#include <io/osim.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

namespace msk::fusion {
namespace {

using io::osim::Function;
using io::osim::FunctionType;

const Function kIdentity{.type = FunctionType::linear_function, .coefficients = {1.0, 0.0}};
const Function kZero{.type = FunctionType::constant, .value = 0.0};

/// A CustomJoint's six axes: the given rotations and translations on their coordinates, the
/// others constant zero about x, y, z.
std::array<io::osim::TransformAxis, 6> transform(
    const std::vector<std::pair<std::string, Eigen::Vector3d>>& rotations,
    const std::vector<std::pair<std::string, Eigen::Vector3d>>& translations) {
  std::array<io::osim::TransformAxis, 6> t;
  for (size_t i = 0; i < 6; ++i)
    t[i] = {.axis = Eigen::Vector3d::Unit(static_cast<Eigen::Index>(i % 3)), .function = kZero};
  for (size_t i = 0; i < rotations.size(); ++i)
    t[i] = {{rotations[i].first}, rotations[i].second.normalized(), kIdentity};
  for (size_t i = 0; i < translations.size(); ++i)
    t[3 + i] = {{translations[i].first}, translations[i].second.normalized(), kIdentity};
  return t;
}

io::osim::Coordinate coordinate(std::string name, io::osim::MotionType type, double value, double lo, double hi) {
  return {.name = std::move(name), .motion_type = type, .default_value = value, .range = {lo, hi}};
}

}  // namespace

InverseKinematicsModel inverse_kinematics_model_of(const model::PatientModel& m, const MarkerModel& markers) {
  io::osim::Model osim;
  osim.name = m.subject;
  using io::osim::MotionType;
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(), z = Eigen::Vector3d::UnitZ();
  bool rooted = false;
  for (const auto& r : m.regions) {
    osim.bodies.push_back({.name = r.name});
    if (!r.parent.empty()) continue;
    // The root moves freely in the lab: rotations about the lab axes through the origin, then
    // translations; at zero it is at rest.
    rooted = true;
    io::osim::Joint j{.name = r.name + "_free", .parent_body = osim.ground.name, .child_body = r.name};
    for (const char* a : {"_rx", "_ry", "_rz"})
      j.coordinates.push_back(coordinate(r.name + a, MotionType::rotational, 0, -M_PI, M_PI));
    for (const char* a : {"_tx", "_ty", "_tz"})
      j.coordinates.push_back(coordinate(r.name + a, MotionType::translational, 0, -100, 100));
    j.spatial_transform = transform({{r.name + "_rx", x}, {r.name + "_ry", y}, {r.name + "_rz", z}},
                                    {{r.name + "_tx", x}, {r.name + "_ty", y}, {r.name + "_tz", z}});
    osim.joints.push_back(std::move(j));
  }
  if (!rooted) throw std::invalid_argument("inverse kinematics: model '" + m.subject + "' has no root region");
  for (const auto& mj : m.joints) {
    if (mj.parent_region.empty()) continue;  // a joint to the ground: the root's free joint stands for it
    if (mj.coordinates.size() > 3)
      throw std::invalid_argument("inverse kinematics: joint " + mj.name + " has " +
                                  std::to_string(mj.coordinates.size()) + " coordinates (three rotations at most)");
    // child = parent * T(c) R(q) R(rest)⁻¹ T(-c): the joint frame at the centre in the parent, the
    // child's frame at the centre turned by the rest rotation in the joint frame.
    Eigen::Quaterniond rest = Eigen::Quaterniond::Identity();
    std::vector<std::pair<std::string, Eigen::Vector3d>> rotations;
    io::osim::Joint j{.name = mj.name,
                      .parent_body = mj.parent_region,
                      .child_body = mj.child_region,
                      .location_in_parent = mj.centre,
                      .location_in_child = mj.centre};
    for (const auto& c : mj.coordinates) {
      rest = rest * Eigen::Quaterniond(Eigen::AngleAxisd(c.rest_value, c.axis.normalized()));
      rotations.emplace_back(c.name, c.axis);
      j.coordinates.push_back(coordinate(c.name, MotionType::rotational, c.rest_value, c.range_min, c.range_max));
    }
    j.orientation_in_child = rest.toRotationMatrix().eulerAngles(0, 1, 2);
    j.spatial_transform = transform(rotations, {});
    osim.joints.push_back(std::move(j));
  }
  io::IkSetup setup;
  setup.name = m.subject;
  for (const auto& r : markers.regions)
    for (const auto& t : r.markers) {
      osim.markers.push_back({.name = t.marker, .body = r.region, .location = t.rest_position});
      setup.marker_tasks.push_back({.name = t.marker, .apply = true, .weight = t.weight});
    }
  InverseKinematicsModel out(osim, std::move(setup));
  out.bodies_in_model_frame = true;
  return out;
}

std::shared_ptr<const InverseKinematicsModel> load_inverse_kinematics(const std::string& ik_setup,
                                                                      const std::string& osim) {
  if (ik_setup.empty() && osim.empty()) return nullptr;
  std::optional<io::IkSetup> setup;
  std::filesystem::path model_file = osim;
  std::optional<io::CoordinateTrial> coordinate_file;
  if (!ik_setup.empty()) {
    setup = io::read_ik_setup(ik_setup);
    const std::filesystem::path folder = std::filesystem::path(ik_setup).parent_path();
    if (model_file.empty()) model_file = folder / setup->model_file;
    const bool from_file = std::any_of(
        setup->coordinate_tasks.begin(), setup->coordinate_tasks.end(),
        [](const auto& t) { return t.apply && t.value_type == io::IkCoordinateTask::ValueType::from_file; });
    const std::string named = setup->coordinate_file.string();
    if (from_file && !named.empty() && named != "Unassigned") coordinate_file = io::read_mot(folder / named);
  }
  auto out = std::make_shared<InverseKinematicsModel>(io::read_osim(model_file), std::move(setup));
  out->coordinate_file = std::move(coordinate_file);
  return out;
}

}  // namespace msk::fusion
