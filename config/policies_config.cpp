#include "config/policies_config.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>

#include "config/json_fields.hpp"

namespace plumbline::config {
namespace {

using nlohmann::json;

// An optional sub-object: its fields and its JSON, or nothing.
struct Section {
  JsonFields fields;
  const json& raw;
};

void reject_unknown(const Section& s, std::initializer_list<const char*> known) {
  for (auto it = s.raw.begin(); it != s.raw.end(); ++it) {
    const std::string& key = it.key();
    if (!key.empty() && key[0] == '_') continue;
    if (std::none_of(known.begin(), known.end(), [&](const char* k) { return key == k; })) {
      std::string list;
      for (const char* k : known) list += (list.empty() ? "" : ", ") + std::string(k);
      s.fields.fail(key, "unknown field (expected one of: " + list + ")");
    }
  }
}

double positive(const Section& s, const char* key, double fallback) {
  const double v = s.fields.number(key, fallback);
  if (!(v > 0.0)) s.fields.fail(key, "must be positive");
  return v;
}

double non_negative(const Section& s, const char* key, double fallback) {
  const double v = s.fields.number(key, fallback);
  if (v < 0.0) s.fields.fail(key, "must not be negative");
  return v;
}

template <typename Read>
void with_section(const Section& parent, const char* key, Read read) {
  if (!parent.fields.has(key)) return;
  const JsonFields fields = parent.fields.object(key);  // fails unless an object
  read(Section{fields, parent.raw.at(key)});
}

void read_attractor(const Section& s, rmp::AttractorParams& a) {
  a.alpha = positive(s, "alpha", a.alpha);
  a.beta = non_negative(s, "beta", a.beta);
  a.c = positive(s, "c", a.c);
}

}  // namespace

control::NavigationParams navigation_params_from_json(const json& j, const std::string& file) {
  const JsonFields top_fields(j, file);
  if (!j.is_object()) top_fields.fail("", "expected a JSON object");
  const Section top{top_fields, j};
  reject_unknown(top, {"ee_navigation", "spring_loading", "depth_servoing", "ee_following", "prism_tracking",
                       "resolve", "base_reference", "end_effector", "wheels", "nominal_period_ns",
                       "max_period_ns"});
  control::NavigationParams p;
  rmp::PolicyParams& pp = p.policies;

  with_section(top, "ee_navigation", [&](const Section& s) {
    reject_unknown(s, {"alpha", "beta", "c", "weight"});
    read_attractor(s, pp.ee_navigation.attractor);
    pp.ee_navigation.weight = non_negative(s, "weight", pp.ee_navigation.weight);
  });
  with_section(top, "spring_loading", [&](const Section& s) {
    rmp::SpringLoadingParams& q = pp.spring_loading;
    reject_unknown(s, {"alpha", "beta", "c", "weight", "set_point", "unloaded_height", "decay"});
    read_attractor(s, q.attractor);
    q.weight = non_negative(s, "weight", q.weight);
    q.unloaded_height = positive(s, "unloaded_height", q.unloaded_height);
    q.set_point = positive(s, "set_point", q.set_point);
    if (q.set_point >= q.unloaded_height) s.fields.fail("set_point", "must be below unloaded_height");
    q.decay = non_negative(s, "decay", q.decay);
  });
  with_section(top, "depth_servoing", [&](const Section& s) {
    rmp::DepthServoingParams& q = pp.depth_servoing;
    reject_unknown(s, {"alpha", "beta", "c", "weight", "platform_offset", "contact_distance"});
    read_attractor(s, q.attractor);
    q.weight = non_negative(s, "weight", q.weight);
    q.platform_offset = non_negative(s, "platform_offset", q.platform_offset);
    q.contact_distance = s.fields.number("contact_distance", q.contact_distance);
  });
  with_section(top, "ee_following", [&](const Section& s) {
    reject_unknown(s, {"alpha", "beta", "c", "weight"});
    read_attractor(s, pp.ee_following.attractor);
    pp.ee_following.weight = non_negative(s, "weight", pp.ee_following.weight);
  });
  with_section(top, "prism_tracking", [&](const Section& s) {
    rmp::PrismTrackingParams& q = pp.prism_tracking;
    reject_unknown(s, {"plane", "fallback", "weight", "plane_max_angle", "min_horizontal_distance"});
    with_section(s, "plane", [&](const Section& a) {
      reject_unknown(a, {"alpha", "beta", "c"});
      read_attractor(a, q.plane);
    });
    with_section(s, "fallback", [&](const Section& a) {
      reject_unknown(a, {"alpha", "beta", "c"});
      read_attractor(a, q.fallback);
    });
    q.weight = non_negative(s, "weight", q.weight);
    q.plane_max_angle = positive(s, "plane_max_angle", q.plane_max_angle);
    if (q.plane_max_angle >= M_PI / 2) s.fields.fail("plane_max_angle", "must be below pi/2 rad");
    q.min_horizontal_distance = positive(s, "min_horizontal_distance", q.min_horizontal_distance);
  });
  with_section(top, "resolve", [&](const Section& s) {
    reject_unknown(s, {"min_metric", "rank_tolerance"});
    p.resolve.min_metric = positive(s, "min_metric", p.resolve.min_metric);
    p.resolve.rank_tolerance = positive(s, "rank_tolerance", p.resolve.rank_tolerance);
    if (p.resolve.rank_tolerance >= 1.0) s.fields.fail("rank_tolerance", "must be below 1");
  });
  with_section(top, "base_reference", [&](const Section& s) {
    control::BaseReferenceLimits& b = p.base;
    reject_unknown(s, {"max_linear_accel", "max_angular_accel", "max_linear_velocity", "max_angular_velocity",
                       "max_horizontal_lead", "max_vertical_lead", "max_angle_lead", "level_attitude"});
    b.max_linear_accel = positive(s, "max_linear_accel", b.max_linear_accel);
    b.max_angular_accel = positive(s, "max_angular_accel", b.max_angular_accel);
    b.max_linear_velocity = positive(s, "max_linear_velocity", b.max_linear_velocity);
    b.max_angular_velocity = positive(s, "max_angular_velocity", b.max_angular_velocity);
    b.max_horizontal_lead = positive(s, "max_horizontal_lead", b.max_horizontal_lead);
    b.max_vertical_lead = positive(s, "max_vertical_lead", b.max_vertical_lead);
    b.max_angle_lead = positive(s, "max_angle_lead", b.max_angle_lead);
    if (b.max_angle_lead >= M_PI) s.fields.fail("max_angle_lead", "must be below pi rad");
    b.level_attitude = s.fields.boolean("level_attitude", b.level_attitude);
  });
  with_section(top, "end_effector", [&](const Section& s) {
    reject_unknown(s, {"max_accel", "max_speed", "max_yaw_rate"});
    p.end_effector.max_accel = positive(s, "max_accel", p.end_effector.max_accel);
    p.end_effector.max_speed = positive(s, "max_speed", p.end_effector.max_speed);
    p.end_effector.max_yaw_rate = positive(s, "max_yaw_rate", p.end_effector.max_yaw_rate);
  });
  with_section(top, "wheels", [&](const Section& s) {
    reject_unknown(s, {"wheel_radius", "mount_radius", "first_wheel_angle", "max_wheel_speed"});
    p.wheels.wheel_radius = positive(s, "wheel_radius", p.wheels.wheel_radius);
    p.wheels.mount_radius = positive(s, "mount_radius", p.wheels.mount_radius);
    p.wheels.first_wheel_angle = s.fields.number("first_wheel_angle", p.wheels.first_wheel_angle);
    p.wheels.max_wheel_speed = positive(s, "max_wheel_speed", p.wheels.max_wheel_speed);
  });
  p.nominal_period_ns = top.fields.integer("nominal_period_ns", p.nominal_period_ns);
  if (p.nominal_period_ns <= 0) top.fields.fail("nominal_period_ns", "must be positive");
  p.max_period_ns = top.fields.integer("max_period_ns", p.max_period_ns);
  if (p.max_period_ns < p.nominal_period_ns) top.fields.fail("max_period_ns", "must be at least nominal_period_ns");
  return p;
}

control::NavigationParams load_navigation_params(const std::string& file) {
  return navigation_params_from_json(JsonFields::parse_file(file), file);
}

}  // namespace plumbline::config
