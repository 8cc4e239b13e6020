// The mock robot's own failsafe when the service goes away: pen in, then hold or land; the service's
// commands do not reach the robot while it acts, and do again once it is over.
#include "drivers/sim_host/service_loss_failsafe.hpp"

#include <gtest/gtest.h>

#include "tests/drivers/sim/sim_test_support.hpp"

namespace plumbline::drivers::sim_host {
namespace {

using sim::testing::quiet_scenario;
using sim::testing::reference_in_building;
using sim::testing::run;

// Steps through the failsafe as the process does, with the service's liveness as given.
void run_with(ServiceLossFailsafe& failsafe, bool service_alive, double seconds) {
  const long steps = static_cast<long>(seconds / to_seconds(failsafe.period()) + 0.5);
  for (long i = 0; i < steps; ++i) {
    failsafe.step();
    failsafe.update(service_alive);
  }
}

TEST(ServiceLossFailsafe, LandsAndStopsTheMotorsWhenTheServiceGoes) {
  sim::MockRobot robot(quiet_scenario(1.5));
  ServiceLossFailsafe failsafe({}, robot);
  const Eigen::Vector3d hover = robot.X_BI().translation();
  failsafe.apply(reference_in_building(robot, hover));
  failsafe.apply(PenCommand{robot.now(), true});
  run_with(failsafe, true, 1.0);
  ASSERT_EQ(failsafe.state(), ServiceLossFailsafe::State::kPassThrough);
  EXPECT_TRUE(robot.pen().extended());
  EXPECT_NEAR(robot.X_BI().translation().z(), hover.z(), 0.05);

  run_with(failsafe, false, 0.5);
  EXPECT_EQ(failsafe.state(), ServiceLossFailsafe::State::kLanding);
  EXPECT_EQ(failsafe.engagements(), 1u);
  EXPECT_FALSE(robot.pen().extended()) << "the pen retracts at once";
  // A late command from the service that is gone does not stop the descent.
  failsafe.apply(reference_in_building(robot, hover));
  failsafe.apply(PenCommand{robot.now(), true});

  run_with(failsafe, false, 12.0);
  EXPECT_EQ(failsafe.state(), ServiceLossFailsafe::State::kLanded);
  EXPECT_FALSE(robot.pen().extended());
  const double z_on_legs = robot.scenario().start.home.z() + robot.scenario().base.landing_leg_length;
  EXPECT_NEAR(robot.X_BI().translation().z(), z_on_legs, 0.03);
  run(robot, 2.0);  // motors off: it stays down
  EXPECT_NEAR(robot.X_BI().translation().z(), z_on_legs, 0.03);

  // The service is back: its commands reach the robot again.
  run_with(failsafe, true, 0.01);
  EXPECT_EQ(failsafe.state(), ServiceLossFailsafe::State::kPassThrough);
  failsafe.apply(PenCommand{robot.now(), true});
  run_with(failsafe, true, 0.5);
  EXPECT_TRUE(robot.pen().extended());
}

TEST(ServiceLossFailsafe, HoldKeepsTheLastReferenceUntilTheServiceReturns) {
  sim::MockRobot robot(quiet_scenario(1.5));
  FailsafeParams params;
  params.action = ServiceLossAction::kHold;
  ServiceLossFailsafe failsafe(params, robot);
  const Eigen::Vector3d hover = robot.X_BI().translation();
  failsafe.apply(reference_in_building(robot, hover));
  run_with(failsafe, true, 0.5);

  run_with(failsafe, false, 0.1);
  EXPECT_EQ(failsafe.state(), ServiceLossFailsafe::State::kHolding);
  failsafe.apply(reference_in_building(robot, hover + Eigen::Vector3d(0.0, 0.0, 0.5)));  // ignored
  run_with(failsafe, false, 3.0);
  EXPECT_NEAR(robot.X_BI().translation().z(), hover.z(), 0.05);

  run_with(failsafe, true, 0.01);
  EXPECT_EQ(failsafe.state(), ServiceLossFailsafe::State::kPassThrough);
  failsafe.apply(reference_in_building(robot, hover + Eigen::Vector3d(0.0, 0.0, 0.3)));
  run_with(failsafe, true, 4.0);
  EXPECT_NEAR(robot.X_BI().translation().z(), hover.z() + 0.3, 0.05);
}

TEST(ServiceLossFailsafe, NeverEngagesBeforeTheServiceWasSeen) {
  sim::MockRobot robot(quiet_scenario(0.0));
  ServiceLossFailsafe failsafe({}, robot);
  run_with(failsafe, false, 1.0);
  EXPECT_EQ(failsafe.state(), ServiceLossFailsafe::State::kPassThrough);
  EXPECT_EQ(failsafe.engagements(), 0u);
}

}  // namespace
}  // namespace plumbline::drivers::sim_host
