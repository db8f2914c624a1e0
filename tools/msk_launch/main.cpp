// msk-launch: runs and supervises a deployment of the pipeline (deploy/*.textproto), shows
// its state, waits for conditions on it, and exports it as systemd units.
// `msk-launch <verb> --help` lists each verb's options.
#include "verbs.hpp"

#include <runtime/run_loop.hpp>

#include <cstdio>
#include <exception>

int main(int argc, char** argv) {
  using namespace msk::launch::cli;
  CLI::App app{"msk-launch: run, supervise, watch and export a deployment of the pipeline"};
  app.require_subcommand(1);
  const std::vector<Verb> verbs{add_check(app), add_run(app), add_status(app), add_wait(app), add_export(app)};
  CLI11_PARSE(app, argc, argv);
  msk::runtime::install_stop_signals();
  try {
    for (const Verb& v : verbs)
      if (v.command->parsed()) return v.run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "msk-launch: %s\n", e.what());
    return 1;
  }
  return 2;
}
