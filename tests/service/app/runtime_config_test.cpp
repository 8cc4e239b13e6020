// The service's robot-side configuration: deploy/config/demo.json as shipped, and bad values named by
// their field.
#include "service/app/runtime_config.hpp"

#include <cmath>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "config/json_fields.hpp"

namespace plumbline::service {
namespace {

TEST(RuntimeConfig, TheDemoFileAsShipped) {
  const RuntimeConfig c = load_runtime_config(PLUMBLINE_SOURCE_DIR "/deploy/config/demo.json");
  EXPECT_EQ(c.publish_rate_hz, 50.0);
  EXPECT_EQ(c.control_realtime_priority, 20);
  EXPECT_NEAR(c.placement_yaw, 135.0 * M_PI / 180.0, 1e-12);
  EXPECT_EQ(c.p_B_station, Eigen::Vector3d(1.0, 1.0, 1.6));
  EXPECT_EQ(c.robot_link.imu_spin_margin, std::chrono::microseconds(300));
  EXPECT_EQ(c.robot_link.receive_realtime_priority, 21);
  EXPECT_TRUE(c.idle_poll);
  EXPECT_TRUE(c.idle_poll_cpus.empty());
}

TEST(RuntimeConfig, EveryRuntimeFieldIsOptional) {
  const RuntimeConfig c = runtime_config_from_json(nlohmann::json::object(), "/etc/plumbline/empty.json");
  const RuntimeConfig defaults;
  EXPECT_EQ(c.control_realtime_priority, defaults.control_realtime_priority);
  EXPECT_EQ(c.publish_rate_hz, defaults.publish_rate_hz);
  EXPECT_EQ(c.robot_link.imu_spin_margin, defaults.robot_link.imu_spin_margin);
  EXPECT_EQ(c.robot_link.receive_realtime_priority, defaults.robot_link.receive_realtime_priority);
  EXPECT_FALSE(c.idle_poll);
  EXPECT_TRUE(c.idle_poll_cpus.empty());
}

TEST(RuntimeConfig, IdlePollingOnTheCpusNamed) {
  const nlohmann::json runtime = {{"idle_poll", true}, {"idle_poll_cpus", {1, 0}}};
  const RuntimeConfig c = runtime_config_from_json({{"runtime", runtime}}, "/etc/plumbline/service.json");
  EXPECT_TRUE(c.idle_poll);
  EXPECT_EQ(c.idle_poll_cpus, (std::vector<int>{1, 0}));
}

TEST(RuntimeConfig, TheSpinMarginInMilliseconds) {
  const auto margin = [](double ms) {
    return runtime_config_from_json({{"robot_link", {{"imu_spin_margin_ms", ms}}}}, "/etc/plumbline/service.json")
        .robot_link.imu_spin_margin;
  };
  EXPECT_EQ(margin(0.0), std::chrono::nanoseconds(0));
  EXPECT_EQ(margin(0.45), std::chrono::microseconds(450));
  EXPECT_EQ(margin(2.5), std::chrono::microseconds(2500));
}

TEST(RuntimeConfig, BadRobotLinkValuesAreNamedByTheirField) {
  const auto field_of = [](const nlohmann::json& link) -> std::string {
    try {
      runtime_config_from_json({{"robot_link", link}}, "/etc/plumbline/service.json");
    } catch (const config::ConfigError& e) {
      EXPECT_EQ(e.file(), "/etc/plumbline/service.json");
      return e.field();
    }
    return "(accepted)";
  };
  EXPECT_EQ(field_of({{"imu_spin_margin_ms", -0.1}}), "robot_link.imu_spin_margin_ms");
  EXPECT_EQ(field_of({{"imu_spin_margin_ms", 3.0}}), "robot_link.imu_spin_margin_ms");
  EXPECT_EQ(field_of({{"imu_spin_margin_ms", "0.3"}}), "robot_link.imu_spin_margin_ms");
  EXPECT_EQ(field_of({{"imu_spin_margin_ms", 0}}), "(accepted)");
  EXPECT_EQ(field_of({{"receive_realtime_priority", 100}}), "robot_link.receive_realtime_priority");
  EXPECT_EQ(field_of({{"receive_realtime_priority", 1.5}}), "robot_link.receive_realtime_priority");
  EXPECT_EQ(field_of({{"receive_realtime_priority", 0}}), "(accepted)");
}

TEST(RuntimeConfig, BadValuesAreNamedByTheirField) {
  const auto field_of = [](const nlohmann::json& runtime) -> std::string {
    try {
      runtime_config_from_json({{"runtime", runtime}}, "/etc/plumbline/service.json");
    } catch (const config::ConfigError& e) {
      EXPECT_EQ(e.file(), "/etc/plumbline/service.json");
      return e.field();
    }
    return "(accepted)";
  };
  EXPECT_EQ(field_of({{"control_realtime_priority", 120}}), "runtime.control_realtime_priority");
  EXPECT_EQ(field_of({{"control_realtime_priority", -1}}), "runtime.control_realtime_priority");
  EXPECT_EQ(field_of({{"control_realtime_priority", 2.5}}), "runtime.control_realtime_priority");
  EXPECT_EQ(field_of({{"control_realtime_priority", 0}}), "(accepted)");
  EXPECT_EQ(field_of({{"publish_rate_hz", 0}}), "runtime.publish_rate_hz");
  EXPECT_EQ(field_of({{"placement_yaw_deg", "north"}}), "runtime.placement_yaw_deg");
  EXPECT_EQ(field_of({{"idle_poll", "yes"}}), "runtime.idle_poll");
  EXPECT_EQ(field_of({{"idle_poll_cpus", 0}}), "runtime.idle_poll_cpus");
  EXPECT_EQ(field_of({{"idle_poll_cpus", {0, -1}}}), "runtime.idle_poll_cpus");
  EXPECT_EQ(field_of({{"idle_poll_cpus", {0.5}}}), "runtime.idle_poll_cpus");
  EXPECT_EQ(field_of({{"idle_poll_cpus", nlohmann::json::array()}}), "(accepted)");
}

}  // namespace
}  // namespace plumbline::service
