#include "service/cli/e1_controller.hpp"

#include <cmath>

#include "core/geometry/so3.hpp"

namespace plumbline::experiments {

using geometry::yaw_of;

E1Controller::E1Controller(const E1ControllerParams& params, const drivers::sim::Scenario& scenario,
                           const CircleTrajectory& trajectory)
    : params_(params),
      trajectory_(trajectory),
      mass_(scenario.base.mass + scenario.end_effector.moving_mass),
      ceiling_z_(scenario.ceiling.height),
      p_IT_rest_(scenario.cad_extrinsics.X_IS * Eigen::Vector3d(0.0, 0.0, scenario.end_effector.rest_height)),
      wheel_radius_(scenario.wheels.wheel_radius),
      mount_radius_(scenario.wheels.mount_radius),
      k_z_(scenario.end_effector.k_z) {
  const double contact_z = ceiling_z_ - p_IT_rest_.z();
  if (!params_.contact) {
    base_z_ = contact_z - params_.free_flight_gap;
  } else if (params_.compliance) {
    base_z_ = contact_z + params_.push_force / k_z_;  // springs compressed by push / k_z
  } else {
    base_z_ = contact_z;
  }
}

Eigen::Vector3d E1Controller::base_reference_B(double t) const {
  const CircleSample c = trajectory_.at(t);
  return Eigen::Vector3d(c.p.x() - p_IT_rest_.x(), c.p.y() - p_IT_rest_.y(), base_z_);
}

void E1Controller::compute(double t, const drivers::sim::MockRobot& robot, BaseReference& base,
                           WheelSpeedCommand& wheels) const {
  const CircleSample c = trajectory_.at(t);
  const geometry::RigidTransform& X_BO = robot.X_BO();
  const Eigen::Matrix3d R_OB = X_BO.rotation().transpose();
  base.t_ns = wheels.t_ns = robot.now();
  base.X_OI = X_BO.inverse() * geometry::RigidTransform(base_reference_B(t));
  const double push = params_.contact ? params_.push_force : 0.0;
  base.v_OI_O = R_OB * Eigen::Vector3d(c.v.x(), c.v.y(), 0.0);
  base.a_OI_O = R_OB * Eigen::Vector3d(c.a.x(), c.a.y(), push / mass_);
  base.w_OI_I.setZero();
  base.alpha_OI_I.setZero();

  wheels.omega = {0.0, 0.0, 0.0};
  if (!params_.actuation) return;
  const geometry::RigidTransform X_BT = robot.X_BT();
  const Eigen::Vector2d v_B = c.v + params_.ee_gain * (c.p - X_BT.translation().head<2>());
  const double yaw_T = yaw_of(X_BT.rotation());
  const double yaw_I = yaw_of(robot.X_BI().rotation());
  const double w_z = -params_.yaw_gain * std::remainder(yaw_T - yaw_I, 2.0 * M_PI);
  const Eigen::Vector2d v_T = Eigen::Rotation2Dd(-yaw_T) * v_B;
  for (int i = 0; i < 3; ++i) {
    const double theta = M_PI / 2.0 + i * 2.0 * M_PI / 3.0;
    wheels.omega[i] = (-std::sin(theta) * v_T.x() + std::cos(theta) * v_T.y() + mount_radius_ * w_z) / wheel_radius_;
  }
}

}  // namespace plumbline::experiments
