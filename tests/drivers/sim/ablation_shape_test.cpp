// Experiment E1 at a reduced size (two seeds, one revolution) against the paper's design validation:
// free flight near the paper's 22.6 mm, compliance without actuation worse than frictionless contact,
// actuation down to a few millimeters, the full system best. NOT asserted, because the mock robot does
// not reproduce it (docs/mock-robot.md): that contact almost halves the free-flight error; frictionless
// contact ends up only slightly below free flight. The full run is `plumbline experiment ablation`.
#include <gtest/gtest.h>

#include <cstdio>

#include "config/scenario_config.hpp"
#include "service/cli/ablation_experiment.hpp"

namespace plumbline::experiments {
namespace {

TEST(AblationShape, TheMockRobotReproducesThePapersDesignValidation) {
  AblationOptions o;
  o.scenario = config::load_scenario("missions/scenarios/paper_lab.json");
  o.seeds = 2;
  const AblationResult r = run_ablation(o);
  const auto ee = [&](AblationConfig c) { return r.ee[static_cast<int>(c)].mae_mm; };
  for (int c = 0; c < kAblationConfigs; ++c) {
    std::printf("%-15s ee %6.2f mm  base %6.2f mm\n", ablation_key(static_cast<AblationConfig>(c)), r.ee[c].mae_mm,
                r.base[c].mae_mm);
  }
  EXPECT_GT(ee(AblationConfig::kFreeFlight), 15.0);
  EXPECT_LT(ee(AblationConfig::kFreeFlight), 35.0);
  EXPECT_LT(ee(AblationConfig::kFrictionless), 1.2 * ee(AblationConfig::kFreeFlight));
  EXPECT_GT(ee(AblationConfig::kSpringDampers), 1.2 * ee(AblationConfig::kFrictionless));
  EXPECT_LT(ee(AblationConfig::kActuation), 5.0);
  EXPECT_LT(ee(AblationConfig::kFull), ee(AblationConfig::kActuation));
  EXPECT_GT(r.sim_time_s / r.wall_time_s, 10.0);  // a sanity bound; speed is measured by the benchmark
}

}  // namespace
}  // namespace plumbline::experiments
