// Fibres as OpenSim path actuators fixed to the origin and insertion bones (see
// fibres/export.hpp): the actuators, the minimal model, and the choice of base document.
#include "osim_export.hpp"

#include <fibres/kinematic.hpp>
#include <io/osim.hpp>

#include <Eigen/Geometry>

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>
#include <system_error>

namespace msk::fibres {

namespace detail {

namespace {

const model::Region& region_of(const model::PatientModel& model, const std::string& name, const std::string& user) {
  const model::Region* r = model.find_region(name);
  if (r == nullptr) throw std::invalid_argument(user + ": no region named '" + name + "' in the model");
  return *r;
}

void check_rest(const FibreFrame& rest, const std::string& where) {
  if (rest.fibres < 1 || rest.segments < 1)
    throw std::invalid_argument(where + ": " + std::to_string(rest.fibres) + " fibres of " +
                                std::to_string(rest.segments) + " segments");
  if (rest.points.cols() != static_cast<Eigen::Index>(rest.fibres) * (rest.segments + 1))
    throw std::invalid_argument(where + ": " + std::to_string(rest.points.cols()) + " points for " +
                                std::to_string(rest.fibres) + " fibres of " + std::to_string(rest.segments) +
                                " segments");
  if (!rest.points.allFinite()) throw std::invalid_argument(where + ": a rest fibre point is not finite");
}

// Whether point k = 0..M of every fibre follows the origin bone: w(k / M) >= 0.5.
std::vector<bool> on_origin(int segments, double a, const std::string& where) {
  std::vector<bool> out;
  try {
    for (int k = 0; k <= segments; ++k) out.push_back(blending_weight(static_cast<double>(k) / segments, a) >= 0.5);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + ": " + e.what());
  }
  return out;
}

std::string point_name(const std::string& actuator, int k) {
  std::array<char, 16> digits{};
  std::snprintf(digits.data(), digits.size(), "%02d", k);
  return actuator + "_p" + digits.data();
}

// Model-frame poses of the two bodies one muscle's fibres hang from.
struct Attachment {
  const model::Region* origin;
  const model::Region* insertion;
  model::Pose origin_inverse;
  model::Pose insertion_inverse;
};

io::osim::Muscle actuator(const MuscleFibres& m, int f, const Attachment& at, const std::vector<bool>& origin,
                          double optimal_force) {
  io::osim::Muscle out{
      .name = fibre_actuator_name(m.muscle, f), .type = "PathActuator", .max_isometric_force = optimal_force};
  for (int k = 0; k <= m.rest.segments; ++k) {
    const bool o = origin[static_cast<std::size_t>(k)];
    const Eigen::Vector3d p = m.rest.point(f, k);
    out.path_points.push_back({.name = point_name(out.name, k),
                               .body = o ? at.origin->name : at.insertion->name,
                               .location = o ? at.origin_inverse * p : at.insertion_inverse * p});
  }
  return out;
}

Eigen::Vector3d euler_xyz(const Eigen::Quaterniond& q) {
  // R = Rx(a) Ry(b) Rz(c), as OpenSim's; + 0 writes -0 as 0.
  return q.normalized().toRotationMatrix().eulerAngles(0, 1, 2) + Eigen::Vector3d::Zero();
}

}  // namespace

std::vector<io::osim::Muscle> fibre_actuators(const model::PatientModel& model,
                                              const std::vector<MuscleFibres>& muscles, double optimal_force) {
  if (!std::isfinite(optimal_force) || optimal_force <= 0)
    throw std::invalid_argument("write_fibres_osim: optimal_force must be positive and finite");
  std::vector<io::osim::Muscle> out;
  std::set<std::string> seen;
  for (const MuscleFibres& m : muscles) {
    const std::string where = "write_fibres_osim: muscle '" + m.muscle + "'";
    if (!seen.insert(m.muscle).second) throw std::invalid_argument(where + " is listed twice");
    const model::Muscle* muscle = model.find_muscle(m.muscle);
    if (muscle == nullptr) throw std::invalid_argument(where + " is not in the model");
    Attachment at{.origin = &region_of(model, muscle->origin_region, where + " (origin)"),
                  .insertion = &region_of(model, muscle->insertion_region, where + " (insertion)")};
    at.origin_inverse = at.origin->rest_pose.inverse();
    at.insertion_inverse = at.insertion->rest_pose.inverse();
    check_rest(m.rest, where);
    const std::vector<bool> origin = on_origin(m.rest.segments, m.blending_parameter, where);
    for (int f = 0; f < m.rest.fibres; ++f) out.push_back(actuator(m, f, at, origin, optimal_force));
  }
  return out;
}

io::OsimModel minimal_osim_model(const model::PatientModel& model, std::vector<io::osim::Muscle> actuators) {
  io::OsimModel osim;
  osim.name = (model.subject.empty() ? std::string("model") : model.subject) + "_fibres";
  osim.credits = "Muscle fibres as path actuators (msk fibre export of '" + model.source + "')";
  for (const model::Region& r : model.regions) {
    const std::string where = "write_fibres_osim: region '" + r.name + "'";
    if (r.name == osim.ground.name) throw std::invalid_argument(where + " has the ground's name");
    const model::Pose parent = r.parent.empty() ? model::Pose{} : region_of(model, r.parent, where).rest_pose;
    const model::Pose in_parent = parent.inverse() * r.rest_pose;
    osim.bodies.push_back({.name = r.name, .mass = 1.0, .inertia = {0.01, 0.01, 0.01, 0.0, 0.0, 0.0}});
    osim.joints.push_back({.name = r.name + "_weld",
                           .type = "WeldJoint",
                           .parent_body = r.parent.empty() ? osim.ground.name : r.parent,
                           .child_body = r.name,
                           .location_in_parent = in_parent.translation,
                           .orientation_in_parent = euler_xyz(in_parent.rotation)});
  }
  osim.muscles = std::move(actuators);
  return osim;
}

std::string exact_number(double v) {
  std::array<char, 32> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  return std::string(buf.data(), ec == std::errc() ? end : buf.data());
}

}  // namespace detail

std::string fibre_actuator_name(const std::string& muscle, int fibre) {
  std::array<char, 16> digits{};
  std::snprintf(digits.data(), digits.size(), "%03d", fibre);
  return muscle + "_fibre" + digits.data();
}

void write_fibres_osim(const std::filesystem::path& out, const model::PatientModel& model,
                       const std::vector<MuscleFibres>& muscles, const OsimExportOptions& options) {
  std::vector<io::osim::Muscle> actuators = detail::fibre_actuators(model, muscles, options.optimal_force);
  std::filesystem::path base = options.base_document;
  std::error_code ec;  // a source that cannot be inspected is not a base document
  if (base.empty() && std::filesystem::path(model.source).extension() == ".osim" &&
      std::filesystem::is_regular_file(model.source, ec))
    base = model.source;
  if (options.minimal_model || base.empty()) {
    io::write_osim(out, detail::minimal_osim_model(model, std::move(actuators)),
                   {.muscle_class = io::OsimMuscleClass::path_actuator});
    return;
  }
  detail::extend_osim_document(base, out, actuators);
}

}  // namespace msk::fibres
