// Loading policies.json: the shipped file loads and states exactly the documented defaults; a partial
// file keeps the defaults; unknown, mistyped and out-of-range fields fail naming the field.
#include "config/policies_config.hpp"

#include <gtest/gtest.h>

#include "config/json_fields.hpp"

namespace plumbline::config {
namespace {

using nlohmann::json;

std::string error_of(const json& j) {
  try {
    navigation_params_from_json(j, "policies.json");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

void expect_same_attractor(const rmp::AttractorParams& a, const rmp::AttractorParams& b) {
  EXPECT_EQ(a.alpha, b.alpha);
  EXPECT_EQ(a.beta, b.beta);
  EXPECT_EQ(a.c, b.c);
}

TEST(PoliciesConfig, TheShippedFileStatesTheDocumentedDefaults) {
  const control::NavigationParams p = load_navigation_params("deploy/config/policies.json");
  const control::NavigationParams d;
  expect_same_attractor(p.policies.ee_navigation.attractor, d.policies.ee_navigation.attractor);
  expect_same_attractor(p.policies.spring_loading.attractor, d.policies.spring_loading.attractor);
  expect_same_attractor(p.policies.depth_servoing.attractor, d.policies.depth_servoing.attractor);
  expect_same_attractor(p.policies.ee_following.attractor, d.policies.ee_following.attractor);
  expect_same_attractor(p.policies.prism_tracking.plane, d.policies.prism_tracking.plane);
  expect_same_attractor(p.policies.prism_tracking.fallback, d.policies.prism_tracking.fallback);
  EXPECT_EQ(p.policies.spring_loading.set_point, d.policies.spring_loading.set_point);
  EXPECT_EQ(p.policies.spring_loading.unloaded_height, d.policies.spring_loading.unloaded_height);
  EXPECT_EQ(p.policies.spring_loading.decay, d.policies.spring_loading.decay);
  EXPECT_EQ(p.policies.depth_servoing.platform_offset, d.policies.depth_servoing.platform_offset);
  EXPECT_EQ(p.policies.depth_servoing.contact_distance, d.policies.depth_servoing.contact_distance);
  EXPECT_EQ(p.policies.prism_tracking.plane_max_angle, d.policies.prism_tracking.plane_max_angle);
  EXPECT_EQ(p.policies.prism_tracking.min_horizontal_distance, d.policies.prism_tracking.min_horizontal_distance);
  EXPECT_EQ(p.resolve.min_metric, d.resolve.min_metric);
  EXPECT_EQ(p.resolve.rank_tolerance, d.resolve.rank_tolerance);
  EXPECT_EQ(p.base.max_linear_accel, d.base.max_linear_accel);
  EXPECT_EQ(p.base.max_vertical_lead, d.base.max_vertical_lead);
  EXPECT_EQ(p.base.max_angle_lead, d.base.max_angle_lead);
  EXPECT_EQ(p.end_effector.max_speed, d.end_effector.max_speed);
  EXPECT_EQ(p.wheels.wheel_radius, d.wheels.wheel_radius);
  EXPECT_EQ(p.wheels.first_wheel_angle, d.wheels.first_wheel_angle);
  EXPECT_EQ(p.wheels.max_wheel_speed, d.wheels.max_wheel_speed);
  EXPECT_EQ(p.nominal_period_ns, d.nominal_period_ns);
  EXPECT_EQ(p.max_period_ns, d.max_period_ns);
}

TEST(PoliciesConfig, APartialFileKeepsTheOtherDefaults) {
  const control::NavigationParams p = navigation_params_from_json(
      json::parse(R"({"spring_loading": {"set_point": 0.010}, "prism_tracking": {"plane": {"alpha": 0.1}}})"),
      "paper.json");
  EXPECT_EQ(p.policies.spring_loading.set_point, 0.010);
  EXPECT_EQ(p.policies.prism_tracking.plane.alpha, 0.1);
  EXPECT_EQ(p.policies.prism_tracking.plane.beta, rmp::PrismTrackingParams{}.plane.beta);
  EXPECT_EQ(p.policies.ee_navigation.attractor.alpha, rmp::EeNavigationParams{}.attractor.alpha);
}

TEST(PoliciesConfig, BadFieldsAreNamed) {
  EXPECT_EQ(error_of(json::parse(R"({"ee_navigaton": {}})")),
            "policies.json: field 'ee_navigaton': unknown field (expected one of: ee_navigation, spring_loading, "
            "depth_servoing, ee_following, prism_tracking, resolve, base_reference, end_effector, wheels, "
            "nominal_period_ns, max_period_ns)");
  EXPECT_EQ(error_of(json::parse(R"({"prism_tracking": {"plane": {"alpha": -1}}})")),
            "policies.json: field 'prism_tracking.plane.alpha': must be positive");
  EXPECT_EQ(error_of(json::parse(R"({"spring_loading": {"beta": "fast"}})")),
            "policies.json: field 'spring_loading.beta': expected a number");
  EXPECT_EQ(error_of(json::parse(R"({"spring_loading": {"set_point": 0.2}})")),
            "policies.json: field 'spring_loading.set_point': must be below unloaded_height");
  EXPECT_EQ(error_of(json::parse(R"({"prism_tracking": {"plane_max_angle": 2.0}})")),
            "policies.json: field 'prism_tracking.plane_max_angle': must be below pi/2 rad");
  EXPECT_EQ(error_of(json::parse(R"({"wheels": 3})")), "policies.json: field 'wheels': expected a JSON object");
  EXPECT_EQ(error_of(json::parse(R"({"max_period_ns": 1000})")),
            "policies.json: field 'max_period_ns': must be at least nominal_period_ns");
  // Comments are allowed anywhere.
  EXPECT_EQ(error_of(json::parse(R"({"_doc": "x", "wheels": {"_source": "y"}})")), "");
}

}  // namespace
}  // namespace plumbline::config
