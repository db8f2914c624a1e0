#pragma once
/// \file The verbs of msk-bag, each a CLI11 subcommand with its own options.
#include <cli/bus_flags.hpp>
#include <recorder/topic_selection.hpp>
#include <runtime/run_loop.hpp>

#include <CLI/CLI.hpp>

#include <atomic>
#include <functional>
#include <string>

namespace msk::recorder::cli {

/// Set by SIGINT / SIGTERM (the node runtime's stop flag): the running verb ends cleanly
/// (files closed).
inline const std::atomic<bool>& g_stop = msk::runtime::stop_flag();

/// The bus options every bus verb takes (libs/cli).
using BusFlags = msk::cli::BusFlags;

/// The topic options of record, play and filter.
struct TopicFlags {
  TopicSelectionOptions selection;
  void add_to(CLI::App& app);
};

/// A verb: its subcommand, and what runs when it was chosen (returns the exit code).
struct Verb {
  CLI::App* command = nullptr;
  std::function<int()> run;
};
Verb add_record(CLI::App& app);
Verb add_play(CLI::App& app);
Verb add_info(CLI::App& app);
Verb add_verify(CLI::App& app);
Verb add_frames(CLI::App& app);
Verb add_recover(CLI::App& app);
Verb add_filter(CLI::App& app);
Verb add_export_scene(CLI::App& app);
Verb add_control(CLI::App& app);

}  // namespace msk::recorder::cli
