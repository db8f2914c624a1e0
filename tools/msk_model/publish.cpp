#include "publish.hpp"

#include <model/model_bus.hpp>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <thread>

namespace msk::cli {
namespace {
volatile std::sig_atomic_t g_stop = 0;
}

int publish(const model::PatientModel& model, const bus::ParticipantOptions& options, double seconds) {
  std::signal(SIGINT, [](int) { g_stop = 1; });
  std::signal(SIGTERM, [](int) { g_stop = 1; });
  bus::Participant participant(options);
  model::ModelPublisher publisher(participant);
  publisher.publish(model);
  std::printf("msk-model: published '%s' revision %u (%zu meshes, %zu regions, %zu muscles) on domain %u via %s\n",
              model.subject.c_str(), model.revision, model.meshes.size(), model.regions.size(), model.muscles.size(),
              options.domain, std::string(bus::to_string(options.vendor)).c_str());
  std::fflush(stdout);
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  // Transient-local parts stay available to late joiners while the writer lives.
  while (g_stop == 0 && (seconds <= 0 || std::chrono::steady_clock::now() < end))
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  return 0;
}

}  // namespace msk::cli
