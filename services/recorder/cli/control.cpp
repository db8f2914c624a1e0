// msk-bag control: sends one command on recorder/control.
#include "verbs.hpp"

#include <recorder_node/recorder_node.hpp>

#include <bus/writer.hpp>
#include <wire/types.hpp>

#include <cstdio>
#include <memory>

namespace msk::recorder::cli {
namespace {

struct ControlFlags {
  BusFlags bus;
  std::string command, recorder, argument;
  uint32_t request_id = 1;
  double wait = 5;
};

int run_control(const ControlFlags& f) {
  bus::Participant participant(f.bus.participant("msk-bag-control"));
  bus::Writer<wire::RecorderCommand> writer(participant, topics::control,
                                            bus::keep_all(bus::qos_for(bus::QosProfile::stream)));
  if (!writer.wait_for_matched(1, std::chrono::milliseconds(static_cast<int64_t>(f.wait * 1e3)))) {
    std::fprintf(stderr, "msk-bag: no recorder listens on %s (domain %u)\n", topics::control,
                 participant.options().domain);
    return 1;
  }
  writer.write({.recorder = f.recorder, .request_id = f.request_id, .command = f.command, .argument = f.argument});
  // Reliable delivery needs the writer alive until the reader acknowledged.
  writer.wait_for_acknowledgments(std::chrono::seconds(2));
  std::printf("msk-bag: sent '%s' to %s\n", f.command.c_str(),
              f.recorder.empty() ? "every recorder" : f.recorder.c_str());
  return 0;
}

}  // namespace

Verb add_control(CLI::App& app) {
  auto flags = std::make_shared<ControlFlags>();
  CLI::App* sub = app.add_subcommand("control", "send a command to running recorders over recorder/control");
  flags->bus.add_to(*sub);
  sub->add_option("command", flags->command, "start, pause, resume, split, snapshot or stop")
      ->required()
      ->check(CLI::IsMember({"start", "pause", "resume", "split", "snapshot", "stop"}));
  sub->add_option("--recorder", flags->recorder, "the recorder's name (default: every recorder)");
  sub->add_option("--argument", flags->argument, "e.g. the snapshot's file");
  sub->add_option("--request-id", flags->request_id, "the request id");
  sub->add_option("--wait", flags->wait, "seconds to wait for a recorder to listen");
  return {sub, [flags] { return run_control(*flags); }};
}

}  // namespace msk::recorder::cli
