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
}

TEST(RuntimeConfig, EveryRuntimeFieldIsOptional) {
  const RuntimeConfig c = runtime_config_from_json(nlohmann::json::object(), "/etc/plumbline/empty.json");
  EXPECT_EQ(c.control_realtime_priority, RuntimeConfig{}.control_realtime_priority);
  EXPECT_EQ(c.publish_rate_hz, RuntimeConfig{}.publish_rate_hz);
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
}

}  // namespace
}  // namespace plumbline::service
