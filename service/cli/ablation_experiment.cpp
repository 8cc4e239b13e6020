#include "service/cli/ablation_experiment.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "drivers/sim/mock_robot.hpp"
#include "service/cli/e1_controller.hpp"

namespace plumbline::experiments {
namespace {

using drivers::sim::AblationSwitches;
using drivers::sim::BodyState;
using drivers::sim::MockRobot;
using drivers::sim::Scenario;

// The paper's Table (design validation): MAE, STD, P90 [mm] of the end-effector (xy) and base (xyz).
struct PaperRow {
  double ee[3];
  double base[3];
};
constexpr PaperRow kPaper[kAblationConfigs] = {
    {{22.6, 13.0, 43.5}, {21.6, 9.0, 33.8}},
    {{14.5, 7.9, 25.0}, {13.2, 5.8, 20.8}},
    {{33.1, 15.3, 54.5}, {15.4, 6.2, 23.6}},
    {{1.3, 0.8, 2.4}, {7.7, 1.5, 9.8}},
    {{1.0, 0.5, 1.7}, {12.2, 3.4, 15.6}},
};

struct RunErrors {
  std::vector<double> ee, base;
  double sim_time = 0.0;
};

RunErrors run_once(const AblationOptions& o, AblationConfig config, std::uint64_t seed) {
  Scenario s = o.scenario;
  s.seed = seed;
  s.ablation = ablation_switches(config);
  // The circle is centered 1 m from the start so the robot starts under its first point.
  const Eigen::Vector2d center = s.start.home.head<2>() + Eigen::Vector2d(1.0, 1.0);
  const CircleTrajectory trajectory(center, o.radius, o.max_speed, o.max_accel, o.revolutions);
  E1ControllerParams cp;
  cp.contact = s.ablation.contact;
  cp.compliance = s.ablation.compliance;
  cp.actuation = s.ablation.actuation;
  cp.push_force = o.push_force;
  cp.ee_gain = o.ee_gain;
  const E1Controller controller(cp, s, trajectory);

  MockRobot robot(s);
  // Start 2 cm below the reference height under the circle's start, at rest (the approach is not E1's).
  BodyState start;
  start.p_BI = controller.base_reference_B(0.0) - Eigen::Vector3d(0.0, 0.0, s.ablation.contact ? 0.03 : 0.0);
  robot.set_base_state(start);

  BaseReference base;
  WheelSpeedCommand wheels;
  const TimeNs control_period = from_seconds(1.0 / s.impedance.rate_hz);
  const TimeNs sample_period = from_seconds(1.0 / o.sample_rate);
  const TimeNs t_motion = from_seconds(o.settle_time);
  const TimeNs t_end = t_motion + from_seconds(trajectory.duration());
  TimeNs next_control = 0, next_sample = t_motion;
  RunErrors errors;
  drivers::SensorBatch batch;
  while (robot.now() < t_end) {
    if (robot.now() >= next_control) {
      const double t = to_seconds(robot.now() - t_motion);
      controller.compute(t, robot, base, wheels);
      robot.apply(base);
      robot.apply(wheels);
      next_control += control_period;
    }
    robot.step();
    robot.take_samples(batch);  // the sensors run as always; E1 uses the truth (motion capture)
    if (robot.now() >= next_sample) {
      const double t = to_seconds(robot.now() - t_motion);
      const Eigen::Vector2d target = trajectory.at(t).p;
      errors.ee.push_back((robot.X_BT().translation().head<2>() - target).norm());
      errors.base.push_back((robot.X_BI().translation() - controller.base_reference_B(t)).norm());
      next_sample += sample_period;
    }
  }
  errors.sim_time = to_seconds(robot.now());
  return errors;
}

}  // namespace

const char* ablation_key(AblationConfig config) {
  switch (config) {
    case AblationConfig::kFreeFlight:
      return "free_flight";
    case AblationConfig::kFrictionless:
      return "frictionless";
    case AblationConfig::kSpringDampers:
      return "spring_dampers";
    case AblationConfig::kActuation:
      return "actuation";
    case AblationConfig::kFull:
      return "full";
  }
  return "?";
}

AblationSwitches ablation_switches(AblationConfig config) {
  AblationSwitches a;
  a.perfect_state = true;
  a.wheels = true;
  a.contact = config != AblationConfig::kFreeFlight;
  a.compliance = config == AblationConfig::kSpringDampers || config == AblationConfig::kFull;
  a.actuation = config == AblationConfig::kActuation || config == AblationConfig::kFull;
  return a;
}

ErrorStatistics error_statistics(std::vector<double> e) {
  ErrorStatistics s;
  s.samples = static_cast<long>(e.size());
  if (e.empty()) return s;
  double sum = 0.0;
  for (double x : e) sum += x;
  const double mean = sum / e.size();
  double var = 0.0;
  for (double x : e) var += (x - mean) * (x - mean);
  const std::size_t k = static_cast<std::size_t>(std::ceil(0.9 * e.size())) - 1;
  std::nth_element(e.begin(), e.begin() + k, e.end());
  s.mae_mm = mean * 1e3;
  s.std_mm = std::sqrt(var / std::max<std::size_t>(1, e.size() - 1)) * 1e3;
  s.p90_mm = e[k] * 1e3;
  return s;
}

AblationResult run_ablation(const AblationOptions& o) {
  AblationResult result;
  const auto wall_start = std::chrono::steady_clock::now();
  for (int c = 0; c < kAblationConfigs; ++c) {
    const auto config = static_cast<AblationConfig>(c);
    std::vector<double> ee, base;
    for (int k = 0; k < o.seeds; ++k) {
      RunErrors r = run_once(o, config, o.first_seed + k);
      ee.insert(ee.end(), r.ee.begin(), r.ee.end());
      base.insert(base.end(), r.base.begin(), r.base.end());
      result.sim_time_s += r.sim_time;
      if (o.progress) {
        const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
        o.progress(std::string("E1 ") + ablation_key(config) + " seed " + std::to_string(o.first_seed + k) + " (" +
                   std::to_string(c * o.seeds + k + 1) + "/" + std::to_string(kAblationConfigs * o.seeds) +
                   "), real-time factor " + std::to_string(static_cast<int>(result.sim_time_s / wall)));
      }
    }
    result.ee[c] = error_statistics(std::move(ee));
    result.base[c] = error_statistics(std::move(base));
  }
  result.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

nlohmann::json ablation_to_json(const AblationResult& r, const AblationOptions& o) {
  nlohmann::json metrics, paper;
  const char* names[3] = {"mae_mm", "std_mm", "p90_mm"};
  for (int i = 0; i < 3; ++i) {
    const std::string n = names[i];
    for (int c = 0; c < kAblationConfigs; ++c) {
      const char* key = ablation_key(static_cast<AblationConfig>(c));
      const ErrorStatistics& ee = r.ee[c];
      const ErrorStatistics& base = r.base[c];
      metrics["ee_" + n][key] = i == 0 ? ee.mae_mm : i == 1 ? ee.std_mm : ee.p90_mm;
      metrics["base_" + n][key] = i == 0 ? base.mae_mm : i == 1 ? base.std_mm : base.p90_mm;
      paper["ee_" + n][key] = kPaper[c].ee[i];
      paper["base_" + n][key] = kPaper[c].base[i];
    }
  }
  nlohmann::json config = {
      {"scenario", o.scenario_file},
      {"controller", "explicit E1 controller (service/cli/e1_controller.hpp), not the core/rmp policies"},
      {"radius_m", o.radius},
      {"max_speed_m_s", o.max_speed},
      {"max_accel_m_s2", o.max_accel},
      {"revolutions", o.revolutions},
      {"settle_time_s", o.settle_time},
      {"push_force_n", o.push_force},
      {"ee_gain_per_s", o.ee_gain},
      {"sample_rate_hz", o.sample_rate},
      {"perfect_state", true},
      {"first_seed", o.first_seed},
      {"errors", "ee: |p_BT - circle| in xy; base: |p_BI - base reference| in xyz; pooled over seeds"},
  };
  return {{"experiment", "ablation"},
          {"id", "E1"},
          {"config", config},
          {"seeds", o.seeds},
          {"metrics", metrics},
          {"paper", paper},
          {"sim_time_s", r.sim_time_s},
          {"wall_time_s", r.wall_time_s},
          {"real_time_factor", r.wall_time_s > 0.0 ? r.sim_time_s / r.wall_time_s : 0.0}};
}

}  // namespace plumbline::experiments
