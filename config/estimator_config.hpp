#pragma once
// Loading the estimator's parameters (core/estimation/estimator_params.hpp) from
// deploy/config/estimator.json. Every field is optional and keeps the struct's documented default; a
// present field must have the right type and a valid value (positive sigmas, periods and windows; mode
// "paper" or "keyframe"), else ConfigError names the file and the field. Durations are in seconds in the
// file (SI), integer nanoseconds in the struct. Fields are documented in docs/estimator.md.

#include <nlohmann/json.hpp>
#include <string>

#include "core/estimation/estimator_params.hpp"

namespace plumbline::config {

estimation::EstimatorParams estimator_params_from_json(const nlohmann::json& json, const std::string& file);

estimation::EstimatorParams load_estimator_params(const std::string& file);

}  // namespace plumbline::config
