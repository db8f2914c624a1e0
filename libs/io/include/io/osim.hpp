#pragma once
/// \file OpenSim .osim models: reading OpenSim 3.x (`<OpenSimDocument Version="30000">`, joints
/// nested in their child Body) and 4.x (Version="40000", JointSet and socket paths) files, and
/// writing OpenSim 4.x files. See io/osim_model.hpp for the model type.
#include <io/error.hpp>
#include <io/osim_model.hpp>

#include <cstddef>
#include <filesystem>
#include <span>
#include <string>

namespace msk::io {

/// Reads the .osim file at `path`.
///
/// Accepts both OpenSim 3.x and 4.x layouts, text that declares UTF-8 but holds Latin-1 bytes
/// (they are transcoded; the model's strings are valid UTF-8) and Windows path separators in
/// mesh files (normalised to '/'). Locations attached to 4.x PhysicalOffsetFrames are folded
/// into their body's frame.
/// \throws IoError when the file cannot be read.
/// \throws ParseError (naming the file and the XML line) for malformed XML, a missing required
///   element or attribute (e.g. a Body's mass, a PathPoint's location or body, a joint's parent),
///   a number that does not parse, a NaN or infinity, a wrong count of values, a reference to an
///   unknown body, frame or coordinate, or an unsupported wrap object class.
OsimModel read_osim(const std::filesystem::path& path);

/// Parses an .osim document held in memory. `name` names the input in errors.
/// \throws ParseError as read_osim does.
OsimModel parse_osim(std::span<const std::byte> bytes, const std::string& name);

/// How write_osim writes muscles.
enum class OsimMuscleClass {
  millard2012_equilibrium_muscle,  ///< Millard2012EquilibriumMuscle with the four muscle parameters.
  path_actuator,                   ///< PathActuator, optimal_force = max_isometric_force.
};

/// How to write an .osim file.
struct OsimWriteOptions {
  OsimMuscleClass muscle_class = OsimMuscleClass::millard2012_equilibrium_muscle;
};

/// Writes `model` as an OpenSim 4.x document (Version 40000): ground, bodies (mass, inertia,
/// meshes, wrap objects), joints (frames as PhysicalOffsetFrames named "<body>_offset",
/// coordinates, CustomJoint spatial transforms), markers and muscles (GeometryPath with
/// PathPoint, ConditionalPathPoint and MovingPathPoint, PathWrapSet). Path point names that repeat
/// within a path get "_<k>" appended (k: 1-based position) since OpenSim 4 needs unique names.
/// Numbers are written in their shortest exact form, so reading the file back gives the same values.
/// A MovingPathPoint axis without a location function is written as a Constant of its location.
/// Joint `reverse` flags and Function::unsupported are not representable.
/// \throws std::invalid_argument when the model is inconsistent: a joint, marker or path point
///   names a body that does not exist, a conditional or moving path point names a coordinate
///   that does not exist, a function is FunctionType::unsupported, or names repeat among bodies,
///   joints, coordinates, markers or muscles.
/// \throws IoError when the file cannot be written.
void write_osim(const std::filesystem::path& path, const OsimModel& model, const OsimWriteOptions& options = {});

/// The document write_osim writes, as UTF-8 text. Throws std::invalid_argument as write_osim.
std::string format_osim(const OsimModel& model, const OsimWriteOptions& options = {});

}  // namespace msk::io
