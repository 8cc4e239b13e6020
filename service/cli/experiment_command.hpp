#pragma once
// `plumbline experiment <name>`: reproduces the paper's experiments against the mock robot (SPEC 7).

#include <CLI/CLI.hpp>

namespace plumbline::cli {

/// Adds `experiment` with its subcommands (`ablation`: E1) to the application.
void add_experiment_command(CLI::App& app);

}  // namespace plumbline::cli
