// Whole missions against the mock robot in lock-step, as `plumbline mission` flies them: takeoff to
// landing, every point marked within its tolerance, deterministic for a seed, and the 20-point plan at
// more than 100 points per hour of flight. The state is the mock's ground truth (the paper's motion
// capture), so these judge navigation, contact and the sequencer apart from the estimator.

#include <gtest/gtest.h>

#include "config/scenario_config.hpp"
#include "missions/plan/plan_format.hpp"
#include "service/runtime/lockstep_mission.hpp"

namespace plumbline::runtime {
namespace {

const std::string kRoot = PLUMBLINE_SOURCE_DIR;

missions::Plan load_plan(const std::string& name) {
  const missions::PlanParseResult r = missions::parse_plan_file(kRoot + "/missions/examples/" + name, std::nullopt, {});
  EXPECT_TRUE(r.ok()) << name;
  return *r.plan;
}

LockstepResult fly(const std::string& plan_name, std::uint64_t seed) {
  drivers::sim::Scenario scenario = config::load_scenario(kRoot + "/missions/scenarios/default.json");
  scenario.seed = seed;
  LockstepOptions options = options_for(scenario);
  options.perfect_state = true;
  options.max_sim_time = 1200.0;
  return run_lockstep_mission("test", load_plan(plan_name), scenario, options);
}

TEST(LockstepMission, SinglePointIsMarkedWithinToleranceForEverySeed) {
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    const LockstepResult r = fly("single-point.json", seed);
    ASSERT_TRUE(r.finished) << "seed " << seed << ": " << r.end_reason;
    ASSERT_EQ(r.report.points.size(), 1u);
    const missions::StakeoutPoint& p = r.report.points[0];
    EXPECT_EQ(p.verdict, "IN") << "seed " << seed << ": " << p.reason;
    // Believed: under the 1 mm convergence threshold. True: within the 5 mm tolerance (the believed tip
    // carries the calibration error of the CAD extrinsics).
    EXPECT_LT(r.report.summary.offset_mean, 1.5e-3) << "seed " << seed;
    ASSERT_TRUE(r.report.summary.true_offset_mean.has_value());
    EXPECT_LT(*r.report.summary.true_offset_mean, 5e-3) << "seed " << seed;
    EXPECT_EQ(r.transitions.back().to, missions::Phase::kDone);
  }
}

// In contact the ceiling holds the platform level on its three wheels, whatever the base's lean (1.5 to 3
// deg in contact). When it levelled the platform only while a wheel of the level platform touched, a
// leaning base made it flip between level and leaning every step: 40 % of NAVIGATE had one wheel or none
// carrying the push, the platform slid on its single wheel and a point failed (estimator, seed 12).
TEST(LockstepMission, InContactTheThreeWheelsShareThePush) {
  drivers::sim::Scenario scenario = config::load_scenario(kRoot + "/missions/scenarios/default.json");
  scenario.seed = 12;
  LockstepOptions options = options_for(scenario);
  options.perfect_state = false;  // the estimator's tilt error adds to the lean the controller holds
  long contact_cycles = 0, fewer_wheels = 0;
  options.trace = [&](const CycleRecord& r, const drivers::sim::MockRobot& robot) {
    const missions::Phase p = r.sequencer.phase;
    if (p != missions::Phase::kNavigate && p != missions::Phase::kMark) return;
    ++contact_cycles;
    int touching = 0;
    for (const drivers::sim::WheelContact& c : robot.end_effector().wheel_contacts()) {
      touching += c.normal_force > 0.0 ? 1 : 0;
    }
    fewer_wheels += touching < 3 ? 1 : 0;
  };
  const LockstepResult r = run_lockstep_mission("test", load_plan("square-100mm.json"), scenario, options);
  ASSERT_TRUE(r.finished) << r.end_reason;
  EXPECT_EQ(r.report.summary.in, 4u);
  ASSERT_GT(contact_cycles, 1000);
  EXPECT_EQ(fewer_wheels, 0) << "of " << contact_cycles << " cycles in NAVIGATE and MARK";
}

TEST(LockstepMission, TheSameSeedFliesTheSameMission) {
  const LockstepResult a = fly("single-point.json", 7);
  const LockstepResult b = fly("single-point.json", 7);
  ASSERT_EQ(a.transitions.size(), b.transitions.size());
  for (std::size_t i = 0; i < a.transitions.size(); ++i) {
    EXPECT_EQ(a.transitions[i].t_ns, b.transitions[i].t_ns);
    EXPECT_EQ(a.transitions[i].reason, b.transitions[i].reason);
  }
  ASSERT_EQ(a.marks.size(), 1u);
  ASSERT_EQ(b.marks.size(), 1u);
  EXPECT_EQ(a.marks[0].p_BT, b.marks[0].p_BT);
}

TEST(LockstepMission, TheBracketPlanIsMarkedWholeAtMoreThanAHundredPointsPerHour) {
  const LockstepResult r = fly("bracket-20.csv", 1);
  ASSERT_TRUE(r.finished) << r.end_reason;
  EXPECT_EQ(r.report.summary.in, 20u);
  ASSERT_GT(r.flight_time, 0.0);
  EXPECT_GT(3600.0 * 20.0 / r.flight_time, 100.0) << "flight time " << r.flight_time << " s";
  // Every mark was made with its believed error under the convergence threshold.
  for (const missions::StakeoutPoint& p : r.report.points) {
    ASSERT_TRUE(p.marked) << p.id;
    EXPECT_LT(p.offset, 1.5e-3) << p.id;
  }
}

// Without any disturbance the approach must make contact on its own: every point of the 100 mm square
// (the first from the transit height, the others after a retract) reaches SPRING_LOAD from DEPTH_SERVO
// within 10 s, never on the 15 s timeout, for seeds whose calibration errors differ. A depth servo that
// creeps into contact (and needs noise to load the springs to the hand-over's 3 mm) fails this.
TEST(LockstepMission, WithoutDisturbanceEveryApproachMakesContactInBoundedTime) {
  for (std::uint64_t seed : {1000u, 3000u}) {
    drivers::sim::Scenario scenario = config::load_scenario(kRoot + "/missions/scenarios/default.json");
    scenario.seed = seed;
    scenario.disturbance.force_sigma = 0.0;
    scenario.disturbance.vertical_force_sigma = 0.0;
    scenario.disturbance.torque_sigma = 0.0;
    LockstepOptions options = options_for(scenario);
    options.perfect_state = true;
    options.max_sim_time = 600.0;
    const LockstepResult r = run_lockstep_mission("test", load_plan("square-100mm.json"), scenario, options);
    ASSERT_TRUE(r.finished) << "seed " << seed << ": " << r.end_reason;
    int approaches = 0;
    TimeNs approach_start = -1;
    for (const missions::Transition& t : r.transitions) {
      if (t.to == missions::Phase::kDepthServo) approach_start = t.t_ns;
      if (t.from != missions::Phase::kDepthServo) continue;
      ++approaches;
      EXPECT_EQ(t.to, missions::Phase::kSpringLoad) << "seed " << seed << ": " << t.reason;
      EXPECT_LT(to_seconds(t.t_ns - approach_start), 10.0) << "seed " << seed << ", approach " << approaches;
    }
    EXPECT_EQ(approaches, 4) << "seed " << seed;  // one per point: no contact lost, no retry
    EXPECT_EQ(r.report.summary.in, 4u) << "seed " << seed;
  }
}

}  // namespace
}  // namespace plumbline::runtime
