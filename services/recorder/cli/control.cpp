// msk-bag control: sends one command on recorder/control.
#include "verbs.hpp"

#include <recorder_node/recorder_node.hpp>

#include <bus/topics.hpp>
#include <bus/writer.hpp>
#include <runtime/reader_matches.hpp>
#include <wire/types.hpp>

#include <algorithm>
#include <chrono>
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
  const auto wait = std::chrono::milliseconds(static_cast<int64_t>(f.wait * 1e3));
  const auto deadline = std::chrono::steady_clock::now() + wait;
  if (!writer.wait_for_matched(1, wait)) {
    std::fprintf(stderr, "msk-bag: no recorder listens on %s (domain %u)\n", topics::control,
                 participant.options().domain);
    return 1;
  }
  // A volatile reader drops a command sent before it has matched this writer; a recorder
  // tells on status/matches when it has (one without status does not, and gets it unconfirmed).
  const auto left =
      std::max(std::chrono::milliseconds(0),
               std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()));
  if (runtime::wait_for_readers_matched(participant, topics::control, writer.guid(), 1, left) == 0)
    std::fprintf(stderr, "msk-bag: no recorder has told on %s that it matched this writer; sending anyway\n",
                 bus::topics::matches);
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
