/// \file The child role of the fusion bus benchmark (pipeline.hpp run_node_role): a
/// FusionNode spinning on its own participant until it is told to stop.
#include "pipeline.hpp"

#include <fusion/inverse_kinematics_mode.hpp>
#include <fusion_node/fusion_node.hpp>
#include <scaling/patient_landmarks.hpp>

#include <algorithm>
#include <cstdio>
#include <stdexcept>

namespace bench {

int run_node_role(const Endpoint& endpoint, const NodeRoleOptions& options, std::chrono::seconds lifetime) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + lifetime;
  msk::fusion::FusionNodeOptions o;
  if (!options.mapping.empty())
    for (const auto& m : msk::scaling::read_marker_mapping(options.mapping))
      o.fusion.markers.assignments.push_back({m.marker, m.landmark, m.weight});
  for (const auto& spec : options.clusters) {
    const auto eq = spec.find('=');
    if (eq == std::string::npos) throw std::invalid_argument("--cluster '" + spec + "': expected REGION=M1,M2,...");
    auto& markers = o.fusion.calibration.clusters[spec.substr(0, eq)];
    for (size_t at = eq + 1; at <= spec.size();) {
      const size_t comma = std::min(spec.find(',', at), spec.size());
      markers.push_back(spec.substr(at, comma - at));
      at = comma + 1;
    }
  }
  o.fusion.calibration.frame_count = 20;
  o.fusion.inverse_kinematics = msk::fusion::load_inverse_kinematics(options.ik_setup, "");
  o.fusion.solver = msk::fusion::parse_fusion_solver(options.solver);
  bus::Participant participant(lossless(participant_options(endpoint, "msk-bench-fusion-node")));
  msk::fusion::FusionNode node(participant, std::move(o));
  const auto zero = std::chrono::milliseconds(0);
  // Ready: model and marker set in (engine built), and both streams matched on our side.
  bool ready = false;
  while (!ready) {
    if (stop_requested() || Clock::now() >= deadline) return 0;
    node.spin_once(std::chrono::milliseconds(20));
    if (node.engine() == nullptr && !node.last_error().empty()) {
      std::fprintf(stderr, "msk-bench-fusion node: %s\n", node.last_error().c_str());
      return 3;
    }
    ready = node.engine() != nullptr && node.wait_for_sources(1, zero) && node.wait_for_subscribers(1, zero);
  }
  std::printf("ready %s\n", node.engine()->inverse_kinematics() ? "inverse_kinematics" : "registration");
  std::fflush(stdout);
  while (!stop_requested() && Clock::now() < deadline) node.spin_once(std::chrono::milliseconds(50));
  const auto& c = node.counters();
  std::printf("counters %llu %llu %llu %llu\n", static_cast<unsigned long long>(c.frames_in),
              static_cast<unsigned long long>(c.frames_out), static_cast<unsigned long long>(c.frames_dropped),
              static_cast<unsigned long long>(c.bad_samples));
  std::fflush(stdout);
  if (!node.last_error().empty())
    std::fprintf(stderr, "msk-bench-fusion node: last error: %s\n", node.last_error().c_str());
  return 0;
}

}  // namespace bench
