// Experiment E1 at a reduced size (three seeds, one revolution), flown through the navigation policies
// (NavigationCycle), against the paper's design validation: free flight near the paper's 22.6 mm with the
// base's xyz error no larger than about the end-effector's xy error (the paper: 21.6 against 22.6 mm; the
// disturbance's vertical sigma decides it), frictionless contact almost halving the free-flight error (the
// paper's ratio 22.6 / 14.5 = 1.56; ours 1.58: contact removes the base's tilt, docs/mock-robot.md),
// compliance without actuation worse than frictionless contact, actuation down to a few millimeters, the
// full system best. The full run is `plumbline experiment ablation`.
#include <gtest/gtest.h>

#include <cstdio>

#include "config/scenario_config.hpp"
#include "service/cli/ablation_experiment.hpp"

namespace plumbline::experiments {
namespace {

TEST(AblationShape, TheMockRobotReproducesThePapersDesignValidation) {
  AblationOptions o;
  o.scenario = config::load_scenario("missions/scenarios/paper_lab.json");
  o.seeds = 3;
  const AblationResult r = run_ablation(o);
  const auto ee = [&](AblationConfig c) { return r.ee[static_cast<int>(c)].mae_mm; };
  const auto base = [&](AblationConfig c) { return r.base[static_cast<int>(c)].mae_mm; };
  for (int c = 0; c < kAblationConfigs; ++c) {
    std::printf("%-15s ee %6.2f mm  base %6.2f mm  normal force %5.1f N\n", ablation_key(static_cast<AblationConfig>(c)),
                r.ee[c].mae_mm, r.base[c].mae_mm, r.normal_force_n[c]);
  }
  EXPECT_GT(ee(AblationConfig::kFreeFlight), 15.0);
  EXPECT_LT(ee(AblationConfig::kFreeFlight), 35.0);
  // Like with like: the paper's base error is xyz and no larger than its free-flight end-effector error;
  // with the free-flight disturbance on z as on x and y it was 1.41 times the end-effector's.
  EXPECT_LT(base(AblationConfig::kFreeFlight), 1.15 * ee(AblationConfig::kFreeFlight));
  EXPECT_GT(ee(AblationConfig::kFreeFlight), 1.35 * ee(AblationConfig::kFrictionless));
  EXPECT_GT(ee(AblationConfig::kSpringDampers), 1.2 * ee(AblationConfig::kFrictionless));
  EXPECT_LT(ee(AblationConfig::kActuation), 5.0);
  EXPECT_LT(ee(AblationConfig::kFull), 0.85 * ee(AblationConfig::kActuation));
  // The base: contact steadies it (no height error), compliance lets it move against the held tool.
  EXPECT_LT(base(AblationConfig::kFrictionless), base(AblationConfig::kFreeFlight));
  EXPECT_GT(base(AblationConfig::kFull), base(AblationConfig::kActuation));
  // Contact was made and held: the springs carry the set point's 15 N, the rigid rods the push the
  // reference's vertical lead allows.
  EXPECT_EQ(r.normal_force_n[static_cast<int>(AblationConfig::kFreeFlight)], 0.0);
  EXPECT_NEAR(r.normal_force_n[static_cast<int>(AblationConfig::kFull)], 15.0, 2.0);
  EXPECT_GT(r.normal_force_n[static_cast<int>(AblationConfig::kActuation)], 10.0);
  EXPECT_GT(r.sim_time_s / r.wall_time_s, 10.0);  // a sanity bound; speed is measured by the benchmark
}

}  // namespace
}  // namespace plumbline::experiments
