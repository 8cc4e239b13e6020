#pragma once
// Loading the robot's fixed extrinsics (core/geometry/frame_chain.hpp) from deploy/config/robot.json.
// Fields and units are documented in docs/frames.md.

#include <nlohmann/json.hpp>
#include <string>

#include "core/geometry/frame_chain.hpp"

namespace plumbline::config {

/// Reads {"X_IV": pose, "p_IP": [x, y, z], "X_IS": pose} (poses as in JsonFields::Pose). Every field is
/// required: an extrinsic silently defaulted would bias every mark. Throws ConfigError naming the field.
geometry::RobotExtrinsics robot_extrinsics_from_json(const nlohmann::json& json, const std::string& file);

/// Parses and reads a robot.json file.
geometry::RobotExtrinsics load_robot_extrinsics(const std::string& file);

}  // namespace plumbline::config
