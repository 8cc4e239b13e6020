#include "config/robot_config.hpp"

#include "config/json_fields.hpp"

namespace plumbline::config {

geometry::RobotExtrinsics robot_extrinsics_from_json(const nlohmann::json& json, const std::string& file) {
  const JsonFields fields(json, file);
  geometry::RobotExtrinsics e;
  e.X_IV = fields.pose("X_IV");
  e.p_IP = fields.vector3("p_IP");
  e.X_IS = fields.pose("X_IS");
  return e;
}

geometry::RobotExtrinsics load_robot_extrinsics(const std::string& file) {
  return robot_extrinsics_from_json(JsonFields::parse_file(file), file);
}

}  // namespace plumbline::config
