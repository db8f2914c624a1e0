#pragma once
// The parts of write_fibres_osim (fibres/export.hpp): the fibres as OpenSim path actuators,
// then either a minimal model around them or a base document extended with them.
#include <fibres/export.hpp>

#include <io/osim_model.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace msk::fibres::detail {

/// Every fibre of every muscle as a PathActuator (type "PathActuator", optimal force in
/// max_isometric_force): PathPoints named "<actuator>_p<k>" on the region bodies (body name =
/// region name), locations in the region frames (m). Throws std::invalid_argument as
/// write_fibres_osim.
std::vector<io::osim::Muscle> fibre_actuators(const model::PatientModel& model,
                                              const std::vector<MuscleFibres>& muscles, double optimal_force);

/// A minimal OpenSim model: one body per region welded to its parent's (or the ground) at the
/// region's rest pose, and `actuators`. Throws std::invalid_argument naming the region when one
/// is named as the ground or its parent is missing.
io::OsimModel minimal_osim_model(const model::PatientModel& model, std::vector<io::osim::Muscle> actuators);

/// Writes to `out` the OpenSim document `base` with `actuators` appended to its ForceSet, in the
/// spelling of its Version. Throws io::IoError (unreadable base, unwritable out), io::ParseError
/// (base is not an OpenSim document), std::invalid_argument (a body missing from the document,
/// an actuator name taken).
void extend_osim_document(const std::filesystem::path& base, const std::filesystem::path& out,
                          const std::vector<io::osim::Muscle>& actuators);

/// `v` in its shortest form that reads back exactly.
std::string exact_number(double v);

}  // namespace msk::fibres::detail
