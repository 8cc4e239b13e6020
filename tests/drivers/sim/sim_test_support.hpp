#pragma once
// Helpers shared by the mock-robot tests: scenarios without the nuisances a test does not look at, and
// references that hold a pose given in B.

#include "drivers/sim/mock_robot.hpp"

namespace plumbline::drivers::sim::testing {

/// The default scenario, optionally without disturbances, starting in hover at `height` above home.
inline Scenario quiet_scenario(double height = 1.5, bool disturbances = false) {
  Scenario s;
  s.start.height = height;
  s.start.yaw = 0.0;  // the sim's tests fly at yaw 0 (reference_in_building's default)
  if (!disturbances) {
    s.disturbance.force_sigma = 0.0;
    s.disturbance.vertical_force_sigma = 0.0;
    s.disturbance.torque_sigma = 0.0;
  }
  return s;
}

/// A BaseReference (in the robot's current O) for the pose of I in B, with a feed-forward force f_B [N].
inline BaseReference reference_in_building(const MockRobot& robot, const Eigen::Vector3d& p_BI, double yaw = 0.0,
                                           const Eigen::Vector3d& f_B = Eigen::Vector3d::Zero()) {
  const geometry::RigidTransform X_BI(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix(), p_BI);
  BaseReference ref;
  ref.t_ns = robot.now();
  ref.X_OI = robot.X_BO().inverse() * X_BI;
  const double m = robot.scenario().base.mass + robot.scenario().end_effector.moving_mass;
  ref.a_OI_O = robot.X_BO().rotation().transpose() * f_B / m;
  return ref;
}

inline void run(MockRobot& robot, double seconds) {
  const long steps = static_cast<long>(seconds / to_seconds(robot.period()) + 0.5);
  for (long i = 0; i < steps; ++i) robot.step();
}

}  // namespace plumbline::drivers::sim::testing
