#include "receive.hpp"

#include <model_bus/model_bus.hpp>

#include <chrono>
#include <cstdio>

namespace msk::cli {

int receive(const bus::ParticipantOptions& options, const std::string& subject, uint32_t min_revision,
            double timeout_s) {
  bus::Participant participant(options);
  model::ModelAssembler assembler(participant, subject);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    auto m = assembler.wait(std::chrono::milliseconds(200));
    if (!m || m->revision < min_revision) continue;
    std::printf("msk-model: received '%s' revision %u from the bus (%s)\n", m->subject.c_str(), m->revision,
                m->source.c_str());
    for (const auto& part : m->meshes)
      std::printf("  mesh %s: %ld vertices, %ld triangles\n", part.name.c_str(),
                  static_cast<long>(part.mesh.vertex_count()), static_cast<long>(part.mesh.triangle_count()));
    for (const auto& r : m->regions) std::printf("  region %s: %zu landmarks\n", r.name.c_str(), r.landmarks.size());
    for (const auto& mu : m->muscles)
      std::printf("  muscle %s: %zu lines of action, %zu obstacles\n", mu.name.c_str(), mu.lines.size(),
                  mu.obstacles.size());
    return 0;
  }
  std::printf("msk-model: no complete model within %.0f s; missing:", timeout_s);
  for (const auto& p : assembler.missing()) std::printf(" %s;", p.c_str());
  for (const auto& p : assembler.rejected()) std::printf(" rejected %s;", p.c_str());
  std::printf("\n");
  return 1;
}

}  // namespace msk::cli
