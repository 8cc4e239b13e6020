// The paper's mission experiments (E2 to E4) at a reduced size, on the mock's ground truth (the paper's
// motion capture) so they run in a second: the JSON carries E1's shape, and the figures are what a
// working system gives: every trial converges below 1 mm, marks land within the tolerance, the square
// keeps its shape. The full runs, with the estimator and both configurations, are in docs/results.md.
#include <gtest/gtest.h>

#include <filesystem>

#include "config/estimator_config.hpp"
#include "config/scenario_config.hpp"
#include "service/cli/mission_experiments.hpp"

namespace plumbline::experiments {
namespace {

MissionExperimentOptions reduced(MissionExperiment e) {
  MissionExperimentOptions o;
  o.experiment = e;
  o.scenario = config::load_scenario("missions/scenarios/default.json");
  o.estimator = config::load_estimator_params("deploy/config/estimator.json");
  o.perfect_state = true;
  o.seeds = 1;
  o.trials = 4;
  o.flights = 1;
  return o;
}

TEST(MissionExperiments, EeConvergenceConvergesBelowOneMillimeterInEveryTrial) {
  const nlohmann::json r = run_mission_experiment(reduced(MissionExperiment::kEeConvergence));
  EXPECT_EQ(r["id"], "E2");
  const nlohmann::json& m = r["metrics"];
  EXPECT_EQ(m["trials"], 4);
  EXPECT_EQ(m["converged_trials"], 4);
  EXPECT_LT(m["final_deviation_mm_max"].get<double>(), 1.0);
  EXPECT_GT(m["initial_deviation_mm_mean"].get<double>(), 1.0);  // transit leaves a deviation to remove
  EXPECT_GT(m["time_to_1mm_s_mean"].get<double>(), 0.0);
  EXPECT_EQ(r["paper"]["time_to_1mm_s_mean"], 5.9);
  const std::string dir = (std::filesystem::temp_directory_path() / "plumbline-e2-plot").string();
  std::filesystem::create_directories(dir);
  const std::string svg = plot_mission_experiment(r, dir);
  EXPECT_GT(std::filesystem::file_size(svg), 500u);
}

TEST(MissionExperiments, AbsoluteMarksLandWithinTolerance) {
  const nlohmann::json r = run_mission_experiment(reduced(MissionExperiment::kAbsolute));
  const nlohmann::json& m = r["metrics"];
  EXPECT_EQ(m["marks"], 1);
  EXPECT_LT(m["abs_error_mm_mean"].get<double>(), 5.0);
  EXPECT_EQ(m["within_10mm_fraction"], 1.0);
}

TEST(MissionExperiments, RelativeSquareKeepsItsShape) {
  const nlohmann::json r = run_mission_experiment(reduced(MissionExperiment::kRelative));
  const nlohmann::json& m = r["metrics"];
  EXPECT_EQ(m["squares"], 1);
  EXPECT_LT(m["rel_error_mm_mean"].get<double>(), 1.5);
  EXPECT_EQ(m["marked_fraction"], 1.0);
}

// E5 and E6 judge the estimator, so they fly on it (one flight each, about 10 s per flight).
TEST(MissionExperiments, DropoutsNeitherThrowTheEstimateNorStopTheMission) {
  MissionExperimentOptions o = reduced(MissionExperiment::kDropout);
  o.perfect_state = false;
  const nlohmann::json r = run_mission_experiment(o);
  const nlohmann::json& m = r["metrics"];
  EXPECT_EQ(m["marked_fraction"], 1.0);
  EXPECT_LT(m["max_jump_on_return_mm"].get<double>(), 20.0);
  EXPECT_LT(m["pos_drift_m_per_s_pose_loss"].get<double>(), 0.05);
  EXPECT_LT(m["yaw_drift_deg_per_s_pose_loss"].get<double>(), 1.2);
}

TEST(MissionExperiments, TheGlobalYawConvergesFromAGoodAndABadGuess) {
  MissionExperimentOptions o = reduced(MissionExperiment::kYawInit);
  o.perfect_state = false;
  const nlohmann::json r = run_mission_experiment(o);
  const nlohmann::json& m = r["metrics"];
  EXPECT_GT(m["yaw_converge_s_good"].get<double>(), 0.0);
  EXPECT_LT(m["yaw_converge_s_good"].get<double>(), 30.0);
  EXPECT_LT(m["yaw_converge_s_bad"].get<double>(), 30.0);
}

}  // namespace
}  // namespace plumbline::experiments
