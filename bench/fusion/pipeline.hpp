#pragma once
/// \file The bus half of the fusion benchmark: a motion source and a region-pose sink in this
/// process (each on its own participant), a FusionNode in a child process (this binary again,
/// `msk-bench-fusion node ...`), all on one loopback domain in a partition of their own.
/// Once every endpoint is matched on both sides, frames are sent paced (latency: source
/// stamp at send, system clock, to region poses taken at the sink) and then as fast as the
/// pipeline takes them (frames/s sustained at the sink).
#include "cases.hpp"
#include "common.hpp"

#include <bus/vendor.hpp>

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

namespace bench {

/// What one pipeline run streams and how.
struct PipelineOptions {
  /// "lhdl" (the scaled LHDL hip + walking_1.c3d), "gait2392" (its .osim and walk, solved by
  /// inverse kinematics with its IK setup) or "phantom" (+ its walk)
  std::string model = "lhdl";
  std::string solver = "auto";  ///< without an IK setup: msk-fusion's --solver (auto, ik, registration)
  std::string deploy_dir;
  uint32_t domain = 0;
  int latency_frames = 2000;  ///< frames sent paced for the latency figures
  double latency_rate_hz = 1000;
  int throughput_frames = 20000;  ///< frames sent as fast as possible
  std::chrono::milliseconds match_timeout{30000};
  std::chrono::milliseconds idle_timeout{5000};  ///< give up when no pose arrives for this long
};

/// Streams `c` (its model published to the node, its mapping and clusters passed to it) with
/// the source on `source` and the node and sink on `fusion`; prints fusion_bus_latency_us
/// (median, p99) and fusion_bus_frames_per_s. \throws std::runtime_error when an endpoint
/// does not match or nothing arrives.
void run_pipeline_pair(const PipelineOptions& options, const FusionCase& c, bus::Vendor source, bus::Vendor fusion);

/// The child role: a FusionNode on `endpoint` (markers mapped through the mapping when given;
/// clusters calibrated from the first 20 frames; solving as the options say). Prints
/// "ready <solver>" (inverse_kinematics or registration) once it has a model and marker set
/// and both its frame reader and its region-pose writer are matched, spins until
/// SIGTERM/SIGINT or `lifetime`, then prints "counters <in> <out> <dropped> <bad>". Returns
/// the exit code.
struct NodeRoleOptions {
  std::string mapping;                ///< marker,landmark CSV (empty: markers match by name)
  std::vector<std::string> clusters;  ///< REGION=M1,M2,...
  std::string ik_setup;               ///< OpenSim IK setup to solve with (empty: the patient model)
  std::string solver = "auto";        ///< without ik_setup: auto, ik or registration
};
int run_node_role(const Endpoint& endpoint, const NodeRoleOptions& options, std::chrono::seconds lifetime);

}  // namespace bench
