#include "drivers/sim/flight_controller.hpp"

#include "core/geometry/so3.hpp"

namespace plumbline::drivers::sim {
namespace {

constexpr double kGravity = 9.81;

Eigen::Vector3d clip_norm(const Eigen::Vector3d& v, double max_norm) {
  const double n = v.norm();
  return n > max_norm ? Eigen::Vector3d(v * (max_norm / n)) : v;
}

}  // namespace

FlightController::FlightController(const ImpedanceParams& params, double mass, const Eigen::Vector3d& inertia_diag)
    : params_(params), mass_(mass), inertia_(inertia_diag) {}

Wrench FlightController::compute(const geometry::RigidTransform& X_OI, const Eigen::Vector3d& v_OI_O,
                                 const Eigen::Vector3d& w_OI_I, double dt) {
  Wrench wrench;
  if (!reference_) return wrench;
  const BaseReference& ref = *reference_;

  const Eigen::Vector3d position_error = X_OI.translation() - ref.X_OI.translation();
  if (params_.ki > 0.0) {
    integral_ = clip_norm(integral_ + dt * position_error, params_.max_integral_accel / params_.ki);
  }
  const Eigen::Vector3d a_cmd =
      clip_norm(ref.a_OI_O - params_.kd * (v_OI_O - ref.v_OI_O) - params_.kp * position_error -
                    params_.ki * integral_,
                params_.max_accel);
  const Eigen::Vector3d gravity_compensation(0.0, 0.0, mass_ * kGravity);
  wrench.force = gravity_compensation + clip_norm(mass_ * a_cmd, params_.max_force_beyond_gravity);

  const Eigen::Matrix3d R_IR = X_OI.rotation().transpose() * ref.X_OI.rotation();  // reference R in I
  const Eigen::Vector3d attitude_error = geometry::log_so3(R_IR.transpose());       // Log(R_ref^T R)
  const Eigen::Vector3d alpha_cmd =
      clip_norm(R_IR * ref.alpha_OI_I - params_.kd_rot * (w_OI_I - R_IR * ref.w_OI_I) -
                    params_.kp_rot * attitude_error,
                params_.max_angular_accel);
  Eigen::Vector3d torque = inertia_.cwiseProduct(alpha_cmd) + w_OI_I.cross(inertia_.cwiseProduct(w_OI_I));
  wrench.torque = torque.cwiseMax(-params_.max_torque).cwiseMin(params_.max_torque);
  return wrench;
}

}  // namespace plumbline::drivers::sim
