#pragma once
// `plumbline mission --plan FILE [--scenario FILE] --seed N [--report OUT.json] [--stakeout OUT.csv]`:
// a whole mission against the mock robot in lock-step (service/runtime/lockstep_mission.hpp).

#include <CLI/CLI.hpp>

namespace plumbline::cli {

void add_mission_command(CLI::App& app);

}  // namespace plumbline::cli
