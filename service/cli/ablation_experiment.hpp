#pragma once
// Experiment E1, the paper's design validation (paper "Results", End-effector; SPEC 7): the robot tracks a
// circle of radius 250 mm at most 5 cm/s and 2.5 cm/s^2 with perfect state (the paper's motion capture),
// in five configurations of the end-effector:
//
//   configuration    contact  wheels  compliance  actuation   paper EE xy MAE / base xyz MAE [mm]
//   free_flight         -       -        -           -         22.6 / 21.6
//   frictionless        x       x        -           -         14.5 / 13.2
//   spring_dampers      x       x        x           -         33.1 / 15.4
//   actuation           x       x        -           x          1.3 /  7.7
//   full                x       x        x           x          1.0 / 12.2
//
// The trajectory is tracked by a small explicit controller of the experiment (e1_controller.hpp), not
// by the navigation policies (core/rmp, core/control landed on main only as E1 was finished; wiring E1
// to them is still to do): the base
// flies the circle with the impedance reference (pushing 15 N into the ceiling in contact), the driven
// wheels steer the pen tip onto the circle with a proportional law on its true position.
// Errors: end-effector = |p_BT - circle| in xy; base = |p_BI - base reference| in xyz; sampled at 100 Hz
// over the circle (from the start of the motion to its end), pooled over all seeds.

#include <array>
#include <cstdint>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "drivers/sim/scenario.hpp"

namespace plumbline::experiments {

enum class AblationConfig { kFreeFlight = 0, kFrictionless, kSpringDampers, kActuation, kFull };
constexpr int kAblationConfigs = 5;

/// The key of a configuration in E1's JSON ("free_flight", ...).
const char* ablation_key(AblationConfig config);
/// The ablation switches of a configuration (perfect state always on).
drivers::sim::AblationSwitches ablation_switches(AblationConfig config);

struct AblationOptions {
  drivers::sim::Scenario scenario;  ///< the base scenario (missions/scenarios/paper_lab.json)
  std::string scenario_file;        ///< for the result's config
  int seeds = 5;
  std::uint64_t first_seed = 1;
  double radius = 0.25;        ///< [m] (paper)
  double max_speed = 0.05;     ///< [m/s] (paper)
  double max_accel = 0.025;    ///< [m/s^2] (paper)
  double revolutions = 1.0;
  double settle_time = 4.0;    ///< [s] at the circle's start before the motion (contact made, springs loaded)
  double push_force = 15.0;    ///< [N] into the ceiling in contact (spring loading: 15 mm on the springs)
  double ee_gain = 3.0;        ///< [1/s] proportional gain of the wheels on the pen-tip error
  double sample_rate = 100.0;  ///< [Hz] error samples
  std::function<void(const std::string&)> progress;  ///< a line per finished run (may be empty)
};

struct ErrorStatistics {
  double mae_mm = 0.0;
  double std_mm = 0.0;
  double p90_mm = 0.0;
  long samples = 0;
};

struct AblationResult {
  std::array<ErrorStatistics, kAblationConfigs> ee;    ///< end-effector xy error per configuration
  std::array<ErrorStatistics, kAblationConfigs> base;  ///< base xyz error per configuration
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
};

/// Runs every configuration for every seed in lock-step with the mock robot.
AblationResult run_ablation(const AblationOptions& options);

/// The experiment's JSON object: experiment, config, seeds, metrics, paper, sim_time_s, wall_time_s.
nlohmann::json ablation_to_json(const AblationResult& result, const AblationOptions& options);

/// MAE, standard deviation (of the absolute errors) and 90th percentile of error magnitudes [m].
ErrorStatistics error_statistics(std::vector<double> errors_m);

}  // namespace plumbline::experiments
