// msk-bag: record any topics of a domain to MCAP, play recordings back, and inspect, recover
// and filter recording files. `msk-bag <verb> --help` lists each verb's options.
#include "verbs.hpp"

#include <cli/main_failure.hpp>
#include <recorder_node/recorder_node.hpp>

#include <csignal>
#include <cstdio>
#include <exception>
#include <vector>

int main(int argc, char** argv) try {
  using namespace msk::recorder::cli;
  CLI::App app{"msk-bag: record topics to MCAP and play them back"};
  app.require_subcommand(1);
  const std::vector<Verb> verbs{add_record(app), add_play(app),         add_info(app),
                                add_verify(app), add_frames(app),       add_recover(app),
                                add_filter(app), add_export_scene(app), add_control(app)};
  CLI11_PARSE(app, argc, argv);
  // Recording only, before any thread (recorder_node.hpp says why); a player's timing does
  // better with an arena per thread.
  if (verbs.front().command->parsed()) msk::recorder::share_one_malloc_arena();
  msk::runtime::install_stop_signals();
  // Past a file-size limit (ulimit -f) writes fail with EFBIG, which ends the recording like
  // a full disk, instead of the signal killing the process mid-chunk.
  std::signal(SIGXFSZ, SIG_IGN);
  for (const Verb& v : verbs)
    if (v.command->parsed()) return v.run();
  return 2;
} catch (const std::exception& e) {
  return msk::cli::report_failure("msk-bag", e);
}
