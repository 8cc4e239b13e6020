#include "core/estimation/imu_preintegration.hpp"

#include <cassert>
#include <cmath>

#include "core/geometry/so3.hpp"

namespace plumbline::estimation {

using geometry::exp_so3;
using geometry::hat;
using geometry::right_jacobian_so3;

void ImuPreintegration::integrate(const Eigen::Vector3d& accel_I, const Eigen::Vector3d& gyro_I, double dt) {
  assert(dt > 0.0);
  samples_.push_back(Sample{accel_I, gyro_I, dt});
  propagate(samples_.back());
}

Eigen::Matrix3d double_integral_so3(const Eigen::Vector3d& phi) {
  const double t2 = phi.squaredNorm();
  const Eigen::Matrix3d H = hat(phi);
  double c1;
  double c2;
  if (t2 < 1e-6) {
    c1 = 1.0 / 6.0 - t2 / 120.0;
    c2 = 1.0 / 24.0 - t2 / 720.0;
  } else {
    const double t = std::sqrt(t2);
    c1 = (t - std::sin(t)) / (t2 * t);
    c2 = (0.5 * t2 - 1.0 + std::cos(t)) / (t2 * t2);
  }
  return 0.5 * Eigen::Matrix3d::Identity() + c1 * H + c2 * H * H;
}

void ImuPreintegration::propagate(const Sample& s) {
  const double dt = s.dt;
  const double dt2 = dt * dt;
  const Eigen::Vector3d a = s.accel - bias_bar_.accel;
  const Eigen::Vector3d w = s.gyro - bias_bar_.gyro;
  const Eigen::Vector3d phi = w * dt;
  const Eigen::Matrix3d dR_step = exp_so3(phi);
  const Eigen::Matrix3d Jr = right_jacobian_so3(phi);
  // The sample is held over the step while the body keeps turning: integrating Exp(w tau) exactly gives
  // the left Jacobian for velocity and N(phi) for position (Euler's I and I/2 to first order), so a
  // constant twist is integrated without discretization error.
  const Eigen::Matrix3d H1 = geometry::left_jacobian_so3(phi);
  const Eigen::Matrix3d H2 = double_integral_so3(phi);
  const Eigen::Matrix3d dR_H1 = dR_ * H1;
  const Eigen::Matrix3d dR_H2 = dR_ * H2;
  const Eigen::Vector3d a1 = H1 * a;
  const Eigen::Vector3d a2 = H2 * a;
  const Eigen::Matrix3d dR_hat_a1 = dR_ * hat(a1);
  const Eigen::Matrix3d dR_hat_a2 = dR_ * hat(a2);

  // Error-state transition (Forster Eq. 62) extended by the bias errors (columns 9-14).
  Matrix15 F = Matrix15::Identity();
  F.block<3, 3>(0, 0) = dR_step.transpose();
  F.block<3, 3>(3, 0) = -dR_hat_a1 * dt;
  F.block<3, 3>(6, 0) = -dR_hat_a2 * dt2;
  F.block<3, 3>(6, 3) = Eigen::Matrix3d::Identity() * dt;
  F.block<3, 3>(0, 12) = -Jr * dt;
  F.block<3, 3>(3, 9) = -dR_H1 * dt;
  F.block<3, 3>(6, 9) = -dR_H2 * dt2;
  // Noise input: gyro, accel white noise (discrete variance sigma^2/dt), then the bias random walks.
  const double var_g = noise_.gyro_noise_density * noise_.gyro_noise_density / dt;
  const double var_a = noise_.accel_noise_density * noise_.accel_noise_density / dt;
  const double var_bg = noise_.gyro_bias_random_walk * noise_.gyro_bias_random_walk * dt;
  const double var_ba = noise_.accel_bias_random_walk * noise_.accel_bias_random_walk * dt;
  const double var_int = noise_.integration_noise_density * noise_.integration_noise_density * dt;
  Eigen::Matrix<double, 9, 3> Ga;
  Ga << Eigen::Matrix3d::Zero(), dR_H1 * dt, dR_H2 * dt2;
  const Eigen::Matrix3d Gg = Jr * dt;
  Matrix15 GQG = Matrix15::Zero();
  GQG.topLeftCorner<3, 3>().noalias() = var_g * Gg * Gg.transpose();
  GQG.topLeftCorner<9, 9>().noalias() += var_a * Ga * Ga.transpose();
  GQG.block<3, 3>(6, 6).diagonal().array() += var_int;
  GQG.block<3, 3>(9, 9).diagonal().array() += var_ba;
  GQG.block<3, 3>(12, 12).diagonal().array() += var_bg;
  cov_ = F * cov_ * F.transpose() + GQG;

  // Bias Jacobians (Forster Appendix B, recursive form): position first, it uses the old v and R terms.
  dp_dba_ += dv_dba_ * dt - dR_H2 * dt2;
  // The held-sample integrals depend on bg through phi too: d(Jl(phi) a)/d bg = hat(a) dt / 2 and
  // d(N(phi) a)/d bg = hat(a) dt / 6 to first order.
  const Eigen::Matrix3d dR_hat_a = dR_ * hat(a);
  dp_dbg_ += dv_dbg_ * dt - dR_hat_a2 * dR_dbg_ * dt2 + dR_hat_a * (dt2 * dt2 / 6.0);
  dv_dba_ -= dR_H1 * dt;
  dv_dbg_ += -dR_hat_a1 * dR_dbg_ * dt + dR_hat_a * (0.5 * dt2);
  dR_dbg_ = dR_step.transpose() * dR_dbg_ - Jr * dt;

  // Increments (Forster Eq. 35 with the exact step), position first for the same reason.
  dp_ += dv_ * dt + dR_ * a2 * dt2;
  dv_ += dR_ * a1 * dt;
  // A product of rotations stays orthonormal to rounding over a window's few hundred samples.
  dR_ = dR_ * dR_step;
  dt_ += dt;
}

void ImuPreintegration::reintegrate(const ImuBias& bias_bar) {
  bias_bar_ = bias_bar;
  dt_ = 0.0;
  dR_.setIdentity();
  dv_.setZero();
  dp_.setZero();
  dR_dbg_.setZero();
  dv_dba_.setZero();
  dv_dbg_.setZero();
  dp_dba_.setZero();
  dp_dbg_.setZero();
  cov_.setZero();
  for (const Sample& s : samples_) propagate(s);
}

void ImuPreintegration::append(const ImuPreintegration& next) {
  for (const Sample& s : next.samples_) {
    samples_.push_back(s);
    propagate(s);
  }
}

Eigen::Matrix3d ImuPreintegration::corrected_delta_R(const ImuBias& bias) const {
  return dR_ * exp_so3(dR_dbg_ * (bias.gyro - bias_bar_.gyro));
}

Eigen::Vector3d ImuPreintegration::corrected_delta_v(const ImuBias& bias) const {
  return dv_ + dv_dba_ * (bias.accel - bias_bar_.accel) + dv_dbg_ * (bias.gyro - bias_bar_.gyro);
}

Eigen::Vector3d ImuPreintegration::corrected_delta_p(const ImuBias& bias) const {
  return dp_ + dp_dba_ * (bias.accel - bias_bar_.accel) + dp_dbg_ * (bias.gyro - bias_bar_.gyro);
}

}  // namespace plumbline::estimation
