#pragma once
// The explicit trajectory controller of experiment E1 (documented stand-in for the navigation policies,
// see ablation_experiment.hpp). It reads the true state (the paper's motion capture) and produces:
//  - the base's impedance reference in O: the circle (minus the nominal I-to-tip offset) with its
//    velocity and acceleration as feed-forward; the height of contact with the springs compressed by
//    push / k_z (compliant) or of bare contact (rigid), plus the push as a feed-forward acceleration; in
//    free flight 5 cm below contact, no push;
//  - the wheel speeds (actuated configurations): v = v_circle + k (p_circle - p_BT) in B, rotated into T,
//    with a yaw rate that aligns the platform with the base, mapped through the omni-wheel kinematics
//    omega_i r = -sin(theta_i) v_x + cos(theta_i) v_y + R w_z.
// The nominal geometry (X_IS, h_0, wheel layout) comes from the CAD values, as the software would have it.

#include "core/common/commands.hpp"
#include "drivers/sim/mock_robot.hpp"
#include "service/cli/circle_trajectory.hpp"

namespace plumbline::experiments {

struct E1ControllerParams {
  bool contact = true;
  bool compliance = true;
  bool actuation = true;
  double push_force = 15.0;        ///< [N]
  double free_flight_gap = 0.05;   ///< [m] tip below the ceiling in free flight
  double ee_gain = 3.0;            ///< [1/s]
  double yaw_gain = 2.0;           ///< [1/s] platform yaw toward the base's
};

class E1Controller {
 public:
  E1Controller(const E1ControllerParams& params, const drivers::sim::Scenario& scenario,
               const CircleTrajectory& trajectory);

  /// The commands at trajectory time t (t < 0: hold the start).
  void compute(double t, const drivers::sim::MockRobot& robot, BaseReference& base, WheelSpeedCommand& wheels) const;
  /// The base's reference position in B at trajectory time t (what the base error is measured against).
  Eigen::Vector3d base_reference_B(double t) const;

 private:
  E1ControllerParams params_;
  const CircleTrajectory& trajectory_;
  double mass_;
  double ceiling_z_;
  Eigen::Vector3d p_IT_rest_;  // nominal tip in I, springs unloaded
  double wheel_radius_, mount_radius_, k_z_;
  double base_z_;
};

}  // namespace plumbline::experiments
