#pragma once
// msk-fusion's inverse kinematics files: what it writes at exit (--write-mot with every coordinate,
// --write-marker-errors), as OpenSim's IK tool writes them. Private to the program.
#include <fusion/engine.hpp>
#include <kinematics/ik_record.hpp>

#include <memory>
#include <optional>
#include <string>

namespace msk::fusion::cli {

/// The solved frames within the setup's time range (all without one), at frame_index / rate.
class IkFiles {
 public:
  explicit IkFiles(std::shared_ptr<const InverseKinematicsModel> model)
      : model_(std::move(model)), record_(model_->multibody) {}
  void add(const FusionFrame& frame, double rate_hz);
  /// Writes what was asked for (empty: not) and says so on stdout. \throws io::IoError.
  void write(const std::string& mot, const std::string& marker_errors) const;

 private:
  std::shared_ptr<const InverseKinematicsModel> model_;
  kinematics::IkRecord record_;
};

}  // namespace msk::fusion::cli
