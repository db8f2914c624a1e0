#include "publish.hpp"

#include <model_bus/model_bus.hpp>
#include <runtime/run_loop.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>

namespace msk::cli {

int publish(const model::PatientModel& model, const bus::ParticipantOptions& options, double seconds) {
  runtime::install_stop_signals();
  bus::Participant participant(options);
  model::ModelPublisher publisher(participant);
  runtime::StatusPublisher status(participant, "model");
  publisher.publish(model);
  std::printf("msk-model: published '%s' revision %u (%zu meshes, %zu regions, %zu muscles) on domain %u via %s\n",
              model.subject.c_str(), model.revision, model.meshes.size(), model.regions.size(), model.muscles.size(),
              options.domain, std::string(bus::to_string(options.vendor)).c_str());
  std::fflush(stdout);
  const runtime::StatusReport ready{
      .state = runtime::State::ready,
      .model_revision = model.revision,
      .message = "publishing '" + model.subject + "' revision " + std::to_string(model.revision)};
  // Transient-local parts stay available to late joiners while the writer lives.
  runtime::run_loop("msk-model", {.seconds = seconds, .quiet = true},
                    {.spin =
                         [&](std::chrono::milliseconds timeout) {
                           status.update(ready);
                           std::this_thread::sleep_for(timeout);
                           return uint64_t{0};
                         },
                     .status = &status});
  return 0;
}

}  // namespace msk::cli
