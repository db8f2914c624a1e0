#pragma once
/// \file The whole wrapping service on the bus: an in-process msk-wrapping node on a real
/// DDS participant fed the sweep's region poses as fast as it takes them (and at the trial
/// rate), measuring the sustained rate at which every muscle's deformed mesh comes out.
#include "sweep.hpp"

#include <string>

namespace bench {

struct ServiceBenchOptions {
  std::string vendor = "cyclonedds";  ///< bus vendor of both participants
  int domain = 120;                   ///< DDS domain (loopback)
  int frames = 600;                   ///< region-pose frames to send (the sweep repeated)
  bool impenetrable = false;          ///< bone impenetrability in the node
};

/// Emits JSON lines: sustained mesh frames/s per muscle and for the slowest muscle, frames
/// dropped (drop-oldest) per muscle, line sets/s. \throws std::runtime_error on bus errors or
/// when the node publishes nothing within its timeouts.
void run_service_bench(const Sweep& sweep, const ServiceBenchOptions& options);

}  // namespace bench
