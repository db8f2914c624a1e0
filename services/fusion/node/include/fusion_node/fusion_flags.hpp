#pragma once
// msk-fusion's command-line options as FusionNodeOptions: one definition for the service's main
// and for a program that runs the fusion node in its own process (msk-analyze --in-process).
#include <fusion_node/fusion_node.hpp>

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace msk::fusion {

/// The options of the fusion itself (not the bus's, not the run's, not the output files').
class FusionFlags {
 public:
  /// Adds --model-subject, --mapping, --weight, --cluster, --retarget, --ik-setup, --osim,
  /// --solver and the other fusion options to `app`.
  void add_to(CLI::App& app);
  /// The node's options from the parsed flags (reads the mapping, the static trial and the
  /// OpenSim model and IK setup they name).
  /// \throws std::invalid_argument for a malformed --cluster or --weight, or --solver with
  ///   --ik-setup/--osim; io::IoError, io::ParseError naming a file; kinematics::KinematicsError.
  FusionNodeOptions node_options() const;

 private:
  std::string model_subject_, stream_subject_, mapping_, static_trial_, ik_setup_, osim_, solver_ = "auto";
  int functional_window_ = 0, calibration_frames_ = 20;
  std::vector<std::string> clusters_, weights_, feet_;
  bool include_anatomical_ = false, retarget_ = false;
  double outlier_mm_ = 15, step_scale_ = 1, functional_min_confidence_ = 0.5;
};

}  // namespace msk::fusion
