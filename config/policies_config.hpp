#pragma once
// Loading the navigation parameters (core/control/control_params.hpp: the five policies' tuning of
// core/rmp/policy_params.hpp and the actuator limits) from deploy/config/policies.json. Fields and their
// meaning are documented in docs/policies.md.

#include <nlohmann/json.hpp>
#include <string>

#include "core/control/control_params.hpp"

namespace plumbline::config {

/// Reads a policies object. Every field is optional and keeps its documented default when absent (so a
/// variant, e.g. the paper's configuration, states only what differs); an unknown field is an error (a
/// misspelled gain must not silently fall back), keys starting with '_' are comments. Values are checked
/// (gains positive, angles in range, ...). Throws ConfigError naming the file and the field.
control::NavigationParams navigation_params_from_json(const nlohmann::json& json, const std::string& file);

/// Parses and reads a policies.json file.
control::NavigationParams load_navigation_params(const std::string& file);

}  // namespace plumbline::config
