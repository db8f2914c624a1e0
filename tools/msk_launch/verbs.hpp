#pragma once
// The verbs of msk-launch, each a CLI11 subcommand with its own options.
#include <CLI/CLI.hpp>

#include <functional>
#include <string>
#include <vector>

namespace msk::launch::cli {

/// A verb: its subcommand and what runs it once parsed (the process's exit code).
struct Verb {
  CLI::App* command;
  std::function<int()> run;
};

Verb add_check(CLI::App& app);
Verb add_run(CLI::App& app);
Verb add_status(CLI::App& app);
Verb add_wait(CLI::App& app);
Verb add_export(CLI::App& app);

/// The directories msk-launch looks for the product's programs in: --bin-dir, $MSK_BIN_DIR,
/// its own folder, the build tree's bin/ (when built there), then $PATH.
std::string find_program_path(const std::string& program, const std::string& bin_dir);

}  // namespace msk::launch::cli
