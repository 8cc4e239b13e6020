#pragma once
// `plumbline plan validate FILE [--format F] [--columns ORDER]` and
// `plumbline plan convert FILE [--format F] [--columns ORDER] --to json`.

#include <CLI/CLI.hpp>

namespace plumbline::cli {

/// Adds the `plan` subcommand and its own subcommands to `app`.
void add_plan_command(CLI::App& app);

}  // namespace plumbline::cli
