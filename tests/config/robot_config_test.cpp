// Loading robot.json: the shipped file loads; a bad file fails naming the field.
#include "config/robot_config.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <limits>

#include "config/json_fields.hpp"

namespace plumbline::config {
namespace {

using nlohmann::json;

json valid_robot() {
  return json::parse(R"({
    "X_IV": {"p": [0.1, 0.0, -0.05], "rpy_deg": [0, 0, 90]},
    "p_IP": [0.0, 0.15, -0.12],
    "X_IS": {"p": [0.0, 0.0, 0.06], "q_wxyz": [1, 0, 0, 0]}
  })");
}

std::string error_of(const json& j) {
  try {
    robot_extrinsics_from_json(j, "robot.json");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(RobotConfig, LoadsTheShippedFile) {
  const geometry::RobotExtrinsics e = load_robot_extrinsics("deploy/config/robot.json");
  EXPECT_NEAR(e.p_IP.norm(), std::hypot(0.15, 0.12), 1e-12);
  EXPECT_NEAR(e.X_IS.translation().z(), 0.06, 1e-12);
}

TEST(RobotConfig, ReadsRollPitchYawInDegrees) {
  const geometry::RobotExtrinsics e = robot_extrinsics_from_json(valid_robot(), "robot.json");
  // Yaw 90 deg: V's x axis points along I's y.
  EXPECT_LT((e.X_IV.rotation() * Eigen::Vector3d::UnitX() - Eigen::Vector3d::UnitY()).norm(), 1e-12);
  EXPECT_TRUE(e.X_IS.rotation().isIdentity(1e-15));
}

TEST(RobotConfig, MissingFieldIsNamed) {
  json j = valid_robot();
  j.erase("p_IP");
  EXPECT_EQ(error_of(j), "robot.json: field 'p_IP': missing");
  j = valid_robot();
  j["X_IS"].erase("p");
  EXPECT_EQ(error_of(j), "robot.json: field 'X_IS.p': missing");
}

TEST(RobotConfig, NonFiniteAndMistypedFieldsAreNamed) {
  json j = valid_robot();
  j["p_IP"][1] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(error_of(j), "robot.json: field 'p_IP': element 1 is not finite");
  j = valid_robot();
  j["X_IV"]["rpy_deg"] = json::array({0, 0});
  EXPECT_EQ(error_of(j), "robot.json: field 'X_IV.rpy_deg': expected an array of 3 numbers");
  j = valid_robot();
  j["X_IS"]["q_wxyz"] = json::array({0, 0, 0, 0});
  EXPECT_EQ(error_of(j), "robot.json: field 'X_IS.q_wxyz': the quaternion is zero");
  j = valid_robot();
  j["X_IV"] = "front";
  EXPECT_EQ(error_of(j), "robot.json: field 'X_IV': expected a JSON object");
}

TEST(RobotConfig, SyntaxErrorNamesTheFileAndPosition) {
  const std::string path = ::testing::TempDir() + "/broken_robot.json";
  {
    std::ofstream out(path);
    out << "{\n  \"p_IP\": [0, 0.15,, -0.12]\n}\n";
  }
  try {
    load_robot_extrinsics(path);
    FAIL() << "a broken file must not load";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find("line 2"), std::string::npos) << what;
  }
}

TEST(RobotConfig, MissingFileIsNamed) {
  EXPECT_THROW(load_robot_extrinsics("/nonexistent/robot.json"), ConfigError);
}

}  // namespace
}  // namespace plumbline::config
