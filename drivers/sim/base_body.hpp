#pragma once
// The flying base as a 6-DoF rigid body with semi-implicit (symplectic) Euler integration:
//   v+ = v + dt F / m,   w+ = w + dt J^-1 (tau - w x J w),   p+ = p + dt v+,   R+ = R Exp(dt w+).
// Velocities are updated first with the forces at the start of the step, then positions with the new
// velocities: stable for a stiff spring k on mass m while dt sqrt(k/m) < 2 (1 kHz with the contact's
// 2e4 N/m per wheel on the 0.3 kg platform gives 0.45).
//
// State: R_BI, p_BI in B; v_BI_B (linear velocity in B); w_BI_I (angular velocity in I). Forces are
// accumulated in B at points in B; torques in B, converted to I once per step.

#include <Eigen/Core>

#include "core/geometry/so3.hpp"

namespace plumbline::drivers::sim {

struct BodyState {
  Eigen::Matrix3d R_BI = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_BI = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_BI_B = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_BI_I = Eigen::Vector3d::Zero();
};

class BaseBody {
 public:
  BaseBody(double mass, const Eigen::Vector3d& inertia_diag)
      : mass_(mass), inertia_(inertia_diag), inverse_inertia_(inertia_diag.cwiseInverse()) {}

  BodyState& state() { return state_; }
  const BodyState& state() const { return state_; }
  double mass() const { return mass_; }
  const Eigen::Vector3d& inertia() const { return inertia_; }

  void clear_forces() {
    force_B_.setZero();
    torque_B_.setZero();
  }
  /// A force [N] in B through the body origin I.
  void add_force(const Eigen::Vector3d& f_B) { force_B_ += f_B; }
  /// A force [N] in B applied at the point p_BQ (in B).
  void add_force_at(const Eigen::Vector3d& f_B, const Eigen::Vector3d& p_BQ) {
    force_B_ += f_B;
    torque_B_ += (p_BQ - state_.p_BI).cross(f_B);
  }
  /// A torque [N m] in B.
  void add_torque(const Eigen::Vector3d& tau_B) { torque_B_ += tau_B; }
  /// A torque [N m] in I.
  void add_torque_body(const Eigen::Vector3d& tau_I) { torque_B_ += state_.R_BI * tau_I; }

  /// Velocity update with the accumulated forces (first half of the semi-implicit step).
  void update_velocity(double dt) {
    state_.v_BI_B += (dt / mass_) * force_B_;
    const Eigen::Vector3d& w = state_.w_BI_I;
    const Eigen::Vector3d tau_I = state_.R_BI.transpose() * torque_B_;
    const Eigen::Vector3d gyroscopic = w.cross(inertia_.cwiseProduct(w));
    state_.w_BI_I += dt * inverse_inertia_.cwiseProduct(tau_I - gyroscopic);
  }

  /// An impulse [N s] in B at p_BQ, applied to the velocities at once (friction solver).
  void apply_impulse_at(const Eigen::Vector3d& impulse_B, const Eigen::Vector3d& p_BQ) {
    state_.v_BI_B += impulse_B / mass_;
    const Eigen::Vector3d angular_I = state_.R_BI.transpose() * (p_BQ - state_.p_BI).cross(impulse_B);
    state_.w_BI_I += inverse_inertia_.cwiseProduct(angular_I);
  }

  /// Inverse inertia in B: R diag(J^-1) R^T.
  Eigen::Matrix3d inverse_inertia_B() const {
    return state_.R_BI * inverse_inertia_.asDiagonal() * state_.R_BI.transpose();
  }

  /// Velocity of a point Q fixed to the body, in B.
  Eigen::Vector3d point_velocity(const Eigen::Vector3d& p_BQ) const {
    return state_.v_BI_B + (state_.R_BI * state_.w_BI_I).cross(p_BQ - state_.p_BI);
  }

  /// Position update with the new velocities (second half).
  void update_position(double dt) {
    state_.p_BI += dt * state_.v_BI_B;
    state_.R_BI = state_.R_BI * geometry::exp_so3(dt * state_.w_BI_I);
  }

  /// Re-orthonormalize the rotation (called now and then against rounding drift).
  void normalize() { state_.R_BI = geometry::normalize_rotation(state_.R_BI); }

 private:
  double mass_;
  Eigen::Vector3d inertia_;
  Eigen::Vector3d inverse_inertia_;
  BodyState state_;
  Eigen::Vector3d force_B_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d torque_B_ = Eigen::Vector3d::Zero();
};

}  // namespace plumbline::drivers::sim
