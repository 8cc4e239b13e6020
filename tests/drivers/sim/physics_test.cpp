// Physics sanity of the mock robot: the base hovers, the spring-damper's energy decays, the contact is
// stable, the wheels follow the nominal kinematics and slip exactly where Coulomb says.
#include <gtest/gtest.h>

#include <cmath>
#include <utility>
#include <vector>

#include "core/geometry/so3.hpp"
#include "drivers/sim/mock_robot.hpp"
#include "tests/drivers/sim/sim_test_support.hpp"

namespace plumbline::drivers::sim {
namespace {

using testing::quiet_scenario;
using testing::reference_in_building;
using testing::run;

// Height of I at which the platform top touches the ceiling with the springs unloaded.
double contact_height(const Scenario& s) {
  return s.ceiling.height - s.cad_extrinsics.X_IS.translation().z() - s.end_effector.rest_height;
}

TEST(MockRobotPhysics, LandedRobotStaysOnItsLegs) {
  Scenario s = quiet_scenario(0.0);
  MockRobot robot(s);
  const Eigen::Vector3d p0 = robot.X_BI().translation();
  run(robot, 2.0);
  EXPECT_LT((robot.X_BI().translation() - p0).norm(), 1e-3);
  EXPECT_NEAR(p0.z(), s.base.landing_leg_length, 2e-3);
}

TEST(MockRobotPhysics, TheDisturbanceActsOnlyWhileTheMotorsRun) {
  // Turbulence and rotor wash are the flight's: a robot resting on its legs with the motors off keeps its
  // place and heading (the leg grip is viscous, so a torque would turn it), an armed one is pushed about.
  Scenario s = quiet_scenario(0.0, true);
  s.disturbance.torque_sigma = 0.5;
  MockRobot robot(s);
  const geometry::RigidTransform X0 = robot.X_BI();
  run(robot, 10.0);
  EXPECT_LT((robot.X_BI().translation() - X0.translation()).norm(), 1e-3);
  EXPECT_LT(geometry::log_so3(X0.rotation().transpose() * robot.X_BI().rotation()).norm(), 1e-4);
  EXPECT_EQ(robot.disturbance_force().norm(), 0.0);
  robot.apply(reference_in_building(robot, X0.translation() + Eigen::Vector3d(0.0, 0.0, 1.0)));
  run(robot, 0.1);
  EXPECT_GT(robot.disturbance_force().norm(), 0.0);
}

TEST(MockRobotPhysics, BaseHoversUnderGravityCompensation) {
  MockRobot robot(quiet_scenario(1.5));
  const Eigen::Vector3d target = robot.X_BI().translation();
  robot.apply(reference_in_building(robot, target));
  run(robot, 5.0);
  EXPECT_LT((robot.X_BI().translation() - target).norm(), 1e-3);
  EXPECT_LT(robot.base_state().v_BI_B.norm(), 1e-3);
}

TEST(MockRobotPhysics, DisturbedHoverStaysNearTheReferenceAndMovesWhenTold) {
  MockRobot robot(quiet_scenario(1.5, true));
  const Eigen::Vector3d target = robot.X_BI().translation() + Eigen::Vector3d(0.5, -0.3, 0.2);
  robot.apply(reference_in_building(robot, target));
  run(robot, 6.0);
  double worst = 0.0;
  for (int i = 0; i < 40; ++i) {
    run(robot, 0.25);
    worst = std::max(worst, (robot.X_BI().translation() - target).norm());
  }
  EXPECT_GT(worst, 1e-3);  // the disturbance does act
  EXPECT_LT(worst, 0.15);
}

// The flight controller closes its loop on the estimate a reference carries (its feedback): an estimate
// 5 cm off in x makes it hold the body 5 cm off the reference, the other way.
TEST(MockRobotPhysics, TheControllerHoldsTheBodyWhereTheFeedbackSaysTheReferenceIs) {
  MockRobot robot(quiet_scenario(1.5));
  const Eigen::Vector3d target = robot.X_BI().translation();
  const Eigen::Vector3d offset_O(0.05, 0.0, 0.0);
  for (int i = 0; i < 2000; ++i) {  // 10 s of 200 Hz references
    BaseReference ref = reference_in_building(robot, target);
    geometry::RigidTransform X_OI_est = robot.X_OI();
    X_OI_est.set_translation(X_OI_est.translation() + offset_O);
    ref.feedback = {true, X_OI_est, robot.v_OI_O()};
    robot.apply(ref);
    run(robot, 0.005);
  }
  const Eigen::Vector3d offset_B = robot.X_BO().rotation() * offset_O;
  EXPECT_LT((robot.X_BI().translation() - (target - offset_B)).norm(), 1e-3);
}

// A feedback that equals the truth at its stamp, even 20 ms old while the base moves, changes nothing:
// the controller takes the estimate's error against the truth at the stamp, not now.
TEST(MockRobotPhysics, AFeedbackEqualToTheTruthAtItsStampChangesNothing) {
  MockRobot plain(quiet_scenario(1.5, true));
  MockRobot with_feedback(quiet_scenario(1.5, true));
  const Eigen::Vector3d start = plain.X_BI().translation();
  std::vector<std::pair<TimeNs, std::pair<geometry::RigidTransform, Eigen::Vector3d>>> history;
  for (int i = 0; i < 800; ++i) {  // 4 s toward a goal 0.4 m away: the base moves at up to ~0.3 m/s
    const Eigen::Vector3d goal = start + Eigen::Vector3d(0.4, -0.2, 0.1);
    plain.apply(reference_in_building(plain, goal));
    BaseReference ref = reference_in_building(with_feedback, goal);
    history.push_back({with_feedback.now(),
                       {with_feedback.X_OI(), with_feedback.v_OI_O()}});
    if (history.size() > 4) {
      const auto& old = history[history.size() - 5];  // 20 ms old
      ref.t_ns = old.first;
      ref.feedback = {true, old.second.first, old.second.second};
    }
    with_feedback.apply(ref);
    run(plain, 0.005);
    run(with_feedback, 0.005);
  }
  EXPECT_GT((plain.X_BI().translation() - start).norm(), 0.3);
  EXPECT_LT((plain.X_BI().translation() - with_feedback.X_BI().translation()).norm(), 1e-9);
  EXPECT_LT((plain.base_state().v_BI_B - with_feedback.base_state().v_BI_B).norm(), 1e-9);
}

TEST(MockRobotPhysics, UnforcedSpringDamperEnergyDecays) {
  Scenario s;
  const CeilingSurface ceiling(s.ceiling);
  AblationSwitches free_platform;
  free_platform.contact = false;
  EndEffector ee(s.end_effector, s.wheels, free_platform, ceiling, s.cad_extrinsics.X_IS, Eigen::Vector3d::Zero(), 0.08);
  BaseBody base(1e9, Eigen::Vector3d::Constant(1e9));  // a fixed base
  base.state().p_BI = Eigen::Vector3d(1.0, 1.0, 1.0);
  ee.reset(base.state());
  const Eigen::Vector3d p_rest = ee.X_BT().translation();
  ee.set_platform_state(p_rest + Eigen::Vector3d(0.010, -0.006, -0.012), Eigen::Vector3d(0.0, 0.05, 0.0), 0.1, 0.0);
  const double e0 = ee.platform_energy(base.state());
  double peak = e0, at_half_second = 0.0;
  const double dt = 1e-3;
  for (int i = 1; i <= 5000; ++i) {
    base.clear_forces();
    ee.add_forces(base);
    ee.update_velocity(dt);
    ee.solve_friction(base, dt);
    ee.update_position(base, dt);
    const double e = ee.platform_energy(base.state());
    peak = std::max(peak, e);
    if (i == 500) at_half_second = e;
  }
  EXPECT_LE(peak, e0 * 1.02);  // semi-implicit Euler: bounded oscillation of the discrete energy only
  EXPECT_LT(at_half_second, 0.5 * e0);
  EXPECT_LT(ee.platform_energy(base.state()), 1e-3 * e0);
  EXPECT_LT((ee.X_BT().translation() - p_rest).norm(), 1e-4);
}

TEST(MockRobotPhysics, PushingAgainstTheCeilingIsStableAndCompressesTheSprings) {
  Scenario s = quiet_scenario(0.0);
  MockRobot robot(s);
  BodyState start;
  start.p_BI = Eigen::Vector3d(4.0, 3.0, contact_height(s) - 0.02);
  robot.set_base_state(start);
  // Reference 15 mm above the contact height with a 15 N feed-forward push: the springs take 15 mm.
  robot.apply(reference_in_building(robot, Eigen::Vector3d(4.0, 3.0, contact_height(s) + 0.015), 0.0,
                                    Eigen::Vector3d(0.0, 0.0, 15.0)));
  run(robot, 4.0);
  ASSERT_TRUE(robot.end_effector().in_contact());
  const double c = robot.compression();
  const double normal = robot.end_effector().total_normal_force();
  run(robot, 0.5);
  EXPECT_NEAR(robot.compression(), c, 2e-4);  // settled, no contact chatter
  EXPECT_GT(c, 0.008);
  EXPECT_LT(c, 0.025);
  // The ceiling carries the push (plus the ceiling effect, less the platform's weight).
  EXPECT_NEAR(normal, s.end_effector.k_z * c - s.end_effector.moving_mass * 9.81, 1.5);
  EXPECT_LT(robot.end_effector().v_BT_B().norm(), 1e-3);
}

// A compliant platform pressed against the ceiling by a fixed base at 15 mm compression.
struct PressedPlatform {
  Scenario s;
  CeilingSurface ceiling{s.ceiling};
  BaseBody base{1e9, Eigen::Vector3d::Constant(1e9)};
  EndEffector ee{s.end_effector, s.wheels, AblationSwitches{}, ceiling, s.cad_extrinsics.X_IS,
                 Eigen::Vector3d(0.0, 0.0, -9.81), 0.08};
  PressedPlatform() {
    base.state().p_BI = Eigen::Vector3d(5.0, 4.0, contact_height(s) + 0.015);
    ee.reset(base.state());
    ee.set_platform_state(Eigen::Vector3d(5.0, 4.0, s.ceiling.height), Eigen::Vector3d::Zero(), 0.0, 0.0);
  }
  void run(double seconds) {
    for (int i = 0; i < static_cast<int>(seconds * 1000); ++i) {
      base.clear_forces();
      ee.add_forces(base);
      ee.update_velocity(1e-3);
      ee.solve_friction(base, 1e-3);
      ee.update_position(base, 1e-3);
    }
  }
};

TEST(MockRobotPhysics, DrivenWheelsMoveThePlatformAsTheNominalKinematicsSay) {
  PressedPlatform p;
  // Twist in T: 5 mm/s along x (T is aligned with B here). omega_i r = -sin(theta_i) v_x + cos v_y + R w.
  std::array<double, 3> omega;
  for (int i = 0; i < 3; ++i) {
    const double theta = M_PI / 2 + i * 2 * M_PI / 3;
    omega[i] = -std::sin(theta) * 0.005 / p.s.wheels.wheel_radius;
  }
  p.ee.set_wheel_command(omega);
  const Eigen::Vector3d x0 = p.ee.X_BT().translation();
  p.run(1.0);
  const Eigen::Vector3d moved = p.ee.X_BT().translation() - x0;
  // About 5 mm along x (less the servo lag and the springs' droop), nothing sideways.
  EXPECT_NEAR(moved.x(), 0.005, 1.2e-3);
  EXPECT_NEAR(moved.y(), 0.0, 2e-4);
  for (const WheelContact& c : p.ee.wheel_contacts()) {
    EXPECT_GT(c.normal_force, 2.0);
    EXPECT_FALSE(c.slipping);
  }
}

TEST(MockRobotPhysics, AWheelSlipsWhenTheCommandedTractionExceedsMuN) {
  PressedPlatform p;
  // Drive along +x into the lateral end stop: the wheels must slip there, traction capped at mu N.
  std::array<double, 3> omega;
  for (int i = 0; i < 3; ++i) {
    const double theta = M_PI / 2 + i * 2 * M_PI / 3;
    omega[i] = -std::sin(theta) * 0.06 / p.s.wheels.wheel_radius;
  }
  p.ee.set_wheel_command(omega);
  p.run(1.5);
  const double mu = p.s.ceiling.surface.traction_mu;
  int slipping = 0;
  for (int i = 0; i < 3; ++i) {
    const WheelContact& c = p.ee.wheel_contacts()[i];
    EXPECT_LE(std::abs(c.traction), mu * c.normal_force * (1.0 + 1e-9));
    if (std::abs(omega[i]) > 1.0) {
      EXPECT_TRUE(c.slipping) << "wheel " << i;
      EXPECT_NEAR(std::abs(c.traction), mu * c.normal_force, 1e-6);
      EXPECT_GT(std::abs(c.slip_speed), 0.5 * std::abs(omega[i]) * p.s.wheels.wheel_radius);
      ++slipping;
    }
  }
  EXPECT_EQ(slipping, 3);  // every wheel has a share of the x drive
  // The platform sits at the lateral end stop.
  EXPECT_GT((p.ee.X_BT().translation() - Eigen::Vector3d(5.0, 4.0, 0.0)).head<2>().norm(),
            p.s.end_effector.lateral_travel);
}

TEST(MockRobotPhysics, PenMarksOnlyWhenPressedAndRecordsTheTruePosition) {
  Scenario s = quiet_scenario(0.0);
  MockRobot robot(s);
  BodyState start;
  start.p_BI = Eigen::Vector3d(4.0, 3.0, contact_height(s) - 0.05);
  robot.set_base_state(start);
  robot.apply(reference_in_building(robot, start.p_BI));
  PenCommand pen;
  pen.extend = true;
  robot.apply(pen);
  run(robot, 1.0);
  EXPECT_TRUE(robot.pen().extended());
  EXPECT_TRUE(robot.marks().empty());  // 5 cm below the ceiling
  robot.apply(reference_in_building(robot, Eigen::Vector3d(4.0, 3.0, contact_height(s) + 0.015), 0.0,
                                    Eigen::Vector3d(0.0, 0.0, 15.0)));
  run(robot, 3.0);
  ASSERT_EQ(robot.marks().size(), 1u);
  const Eigen::Vector3d tip = robot.X_BT().translation();
  EXPECT_LT((robot.marks()[0].p_B - tip).head<2>().norm(), 3e-3);
  EXPECT_DOUBLE_EQ(robot.marks()[0].p_B.z(), s.ceiling.height);
}

TEST(MockRobotPhysics, AJammedPenNeverMarksAndReportsRetracted) {
  Scenario s = quiet_scenario(0.0);
  s.pen.jam_after_actuations = 0;
  MockRobot robot(s);
  BodyState start;
  start.p_BI = Eigen::Vector3d(4.0, 3.0, contact_height(s) - 0.01);
  robot.set_base_state(start);
  robot.apply(reference_in_building(robot, Eigen::Vector3d(4.0, 3.0, contact_height(s) + 0.015), 0.0,
                                    Eigen::Vector3d(0.0, 0.0, 15.0)));
  PenCommand pen;
  pen.extend = true;
  robot.apply(pen);
  SensorBatch batch;
  bool ever_extended = false;
  for (int i = 0; i < 3000; ++i) {
    robot.step();
    robot.take_samples(batch);
    for (const PenStateSample& p : batch.pen) ever_extended |= p.extended;
  }
  EXPECT_TRUE(robot.pen().jammed());
  EXPECT_FALSE(ever_extended);
  EXPECT_TRUE(robot.marks().empty());
}

}  // namespace
}  // namespace plumbline::drivers::sim
