#pragma once
/// \file OpenSim's inverse kinematics setup (an OpenSimDocument with an InverseKinematicsTool,
/// 3.x or 4.x): the tasks and their weights, the files it names and the solver settings, as
/// OpenSim's IK tool reads them.
#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace msk::io {

/// An IKMarkerTask: the marker of that name (model and trial) weighs `weight` in the sum.
struct IkMarkerTask {
  std::string name;
  bool apply = true;
  double weight = 1;
};

/// An IKCoordinateTask: the coordinate is drawn to a value with weight `weight`.
struct IkCoordinateTask {
  enum class ValueType { default_value, manual_value, from_file };
  std::string name;
  bool apply = true;
  double weight = 1;
  ValueType value_type = ValueType::default_value;
  double value = 0;  ///< the target with manual_value (the model's units: rad or m)
};

struct IkSetup {
  std::string name;  ///< the tool's name attribute
  std::filesystem::path model_file, marker_file, coordinate_file, output_motion_file, results_directory;
  double constraint_weight = 0;  ///< infinity when the file says "Infinity"
  double accuracy = 1e-5;
  std::optional<std::array<double, 2>> time_range;  ///< s, inclusive
  bool report_errors = true;
  std::vector<IkMarkerTask> marker_tasks;
  std::vector<IkCoordinateTask> coordinate_tasks;
};

/// Reads a setup file; relative paths in it stay as written (resolve them against the file's
/// folder, as OpenSim does). \throws IoError, ParseError naming the file and the line.
IkSetup read_ik_setup(const std::filesystem::path& path);
/// Parses setup text; `name` labels errors.
IkSetup parse_ik_setup(std::span<const std::byte> bytes, const std::string& name);

}  // namespace msk::io
