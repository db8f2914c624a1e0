#pragma once
// What the viewer bridge adds to the latency from a sample's source stamp to a browser having
// it: per item (region poses, and each muscle's surface and fibres), the WebSocket client's
// receive time minus the stamp, against a plain bus reader of the same samples in another
// participant of the same vendor (the peer).
#include <bus/vendor.hpp>
#include <model/patient_model.hpp>

#include <cstdint>
#include <string>

namespace bench {

struct ViewerBenchConfig {
  bus::Vendor vendor = bus::Vendor::cyclone;
  uint32_t domain = 0;
  std::string deploy_dir;
  std::string model_name;  ///< for the result lines ("phantom", "lhdl")
  uint64_t frames = 1000;
  double rate_hz = 100;
  uint16_t port = 0;     ///< the bridge's port (0: any)
  double serve_s = 0;    ///< serve mode: publish and serve this long, no measurement
  std::string web_root;  ///< the page's files (serve mode); empty: none (the protocol only)
};

/// Runs the latency measurement and prints its result lines.
/// \throws std::runtime_error when the bridge gets no model or the client no frames.
void run_latency_bench(const msk::model::PatientModel& model, const ViewerBenchConfig& config);

/// Serves `model` with synthetic frames at config.rate_hz for config.serve_s seconds through
/// a bridge on config.port, printing "msk-bench-viewer: serving URL" on stderr first (for a
/// browser to measure the page), then the bridge's counters as result lines.
void run_serve(const msk::model::PatientModel& model, const ViewerBenchConfig& config);

}  // namespace bench
