#include "payloads.hpp"

#include <cmath>
#include <numbers>

namespace bench {
namespace {

/// A hash of (a, b) in [0, 1): reproducible noise without a generator to carry around.
double noise(uint64_t a, uint64_t b) {
  uint64_t x = a * 0x9E3779B97F4A7C15ull ^ (b + 0x632BE59BD9B4E019ull);
  x ^= x >> 31;
  x *= 0xBF58476D1CE4E5B9ull;
  x ^= x >> 29;
  return static_cast<double>(x >> 11) * 0x1.0p-53;
}

/// A frame header for frame `frame` (stamped now by the writer anyway).
msk::wire::FrameHeader header_of(uint64_t frame) {
  return {.frame_index = frame, .source_stamp_ns = 0, .model_revision = 1};
}

}  // namespace

msk::wire::DeformedMesh mesh_sample(uint64_t frame, size_t vertices) {
  msk::wire::DeformedMesh m{.subject = "bench", .muscle = "gluteus_maximus_r", .header = header_of(frame)};
  m.vertices.resize(3 * vertices);
  const double bulge = 1.0 + 0.05 * std::sin(0.1 * static_cast<double>(frame));
  const auto rings = static_cast<size_t>(std::sqrt(static_cast<double>(vertices))) + 1;
  for (size_t v = 0; v < vertices; ++v) {
    const double u = std::numbers::pi * static_cast<double>(v / rings) / static_cast<double>(rings);
    const double w = 2 * std::numbers::pi * static_cast<double>(v % rings) / static_cast<double>(rings);
    const double jitter = 1e-4 * noise(frame, v);
    m.vertices[3 * v] = static_cast<float>(0.04 * bulge * std::sin(u) * std::cos(w) + jitter);
    m.vertices[3 * v + 1] = static_cast<float>(0.03 * bulge * std::sin(u) * std::sin(w) - jitter);
    m.vertices[3 * v + 2] = static_cast<float>(0.85 + 0.12 * std::cos(u) + jitter);
  }
  m.diagnostics = {.volume_error_percent = 0.4, .iterations = 3};
  return m;
}

msk::wire::MarkerFrame marker_frame(uint64_t frame, size_t markers) {
  msk::wire::MarkerFrame f{.subject = "bench", .header = header_of(frame)};
  f.positions.resize(3 * markers);
  f.valid.resize(markers);
  const double t = static_cast<double>(frame) / 200.0;
  for (size_t k = 0; k < markers; ++k) {
    const double phase = 0.3 * static_cast<double>(k);
    f.positions[3 * k] = static_cast<float>(0.5 * std::sin(t + phase) + 0.01 * noise(frame, 3 * k));
    f.positions[3 * k + 1] = static_cast<float>(0.2 * std::cos(t + phase) + 0.01 * noise(frame, 3 * k + 1));
    f.positions[3 * k + 2] = static_cast<float>(0.1 + 1.6 * static_cast<double>(k) / static_cast<double>(markers) +
                                                0.02 * std::sin(2 * t + phase) + 0.01 * noise(frame, 3 * k + 2));
    f.valid[k] = noise(frame, k + 7919) > 0.02;
  }
  return f;
}

}  // namespace bench
