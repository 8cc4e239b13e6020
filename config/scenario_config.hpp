#pragma once
// Loading a mock-robot scenario (drivers/sim/scenario.hpp) from missions/scenarios/*.json.
//
// A scenario file is one JSON object. Every parameter is required, its unit is part of its key
// (`mass_kg`, `force_sigma_n`) and a sibling key with a leading underscore (`_mass_kg`) states its
// source; keys starting with "_" are documentation and ignored. A file may start from another one:
// {"extends": "default.json", ...} merges its own fields over the named file's (RFC 7386 merge patch,
// path relative to the file), so a fault scenario states only what differs from the default. The
// robot's CAD extrinsics come from the robot.json named by "robot_config" (relative to the file).
// Every error is a ConfigError naming the file and the field's dotted path.

#include <nlohmann/json.hpp>
#include <string>

#include "drivers/sim/scenario.hpp"

namespace plumbline::config {

/// Reads a fully merged scenario object; `file` names it in errors and anchors relative paths.
drivers::sim::Scenario scenario_from_json(const nlohmann::json& json, const std::string& file);

/// Parses a scenario file, resolving "extends" chains (at most 8 deep).
drivers::sim::Scenario load_scenario(const std::string& file);

/// The merged JSON of a scenario file after resolving "extends" (for tools that print a scenario).
nlohmann::json load_scenario_json(const std::string& file);

}  // namespace plumbline::config
