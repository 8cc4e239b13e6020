#include "core/estimation/imu_preintegration.hpp"

#include <cassert>
#include <cmath>

#include "core/estimation/imu_covariance_step.hpp"
#include "core/geometry/so3.hpp"

namespace plumbline::estimation {

using geometry::exp_so3;
using geometry::hat;

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Below this angle the four coefficients below are their Taylor series in t^2 through t^10, whose first
// omitted term is below 1e-18 relative there (no sine, cosine or square root). The closed forms lose
// digits to cancellation at small angles, c's as eps / t^2 absolute in N (1e-10 at 1e-3 rad; 3e-15 at
// the threshold).
constexpr double kSeriesAngle2 = 0.04;  // t^2, t = 0.2 rad

// s = sin t / t, a = (1 - cos t)/t^2, b = (t - sin t)/t^3, c = (t^2/2 - 1 + cos t)/t^4 of t = |phi|:
//   Exp = I + s W + a W^2,  Jl = I + a W + b W^2,  N = I/2 + b W + c W^2,  W = hat(phi).
struct StepCoefficients {
  double s;
  double a;
  double b;
  double c;
};

StepCoefficients step_coefficients(double t2) {
  StepCoefficients k;
  if (t2 < kSeriesAngle2) {
    k.s = 1.0 + t2 * (-1.0 / 6 +
                      t2 * (1.0 / 120 + t2 * (-1.0 / 5040 + t2 * (1.0 / 362880 + t2 * (-1.0 / 39916800)))));
    k.a =
        0.5 + t2 * (-1.0 / 24 +
                    t2 * (1.0 / 720 + t2 * (-1.0 / 40320 + t2 * (1.0 / 3628800 + t2 * (-1.0 / 479001600)))));
    k.b = 1.0 / 6 +
          t2 * (-1.0 / 120 +
                t2 * (1.0 / 5040 + t2 * (-1.0 / 362880 + t2 * (1.0 / 39916800 + t2 * (-1.0 / 6227020800)))));
    k.c = 1.0 / 24 +
          t2 * (-1.0 / 720 + t2 * (1.0 / 40320 + t2 * (-1.0 / 3628800 +
                                                       t2 * (1.0 / 479001600 + t2 * (-1.0 / 87178291200)))));
  } else {
    const double t = std::sqrt(t2);
    const double sin_t = std::sin(t);
    const double cos_t = std::cos(t);
    k.s = sin_t / t;
    k.a = (1.0 - cos_t) / t2;
    k.b = (t - sin_t) / (t2 * t);
    k.c = (0.5 * t2 - 1.0 + cos_t) / (t2 * t2);
  }
  return k;
}

// d I + p W + q W^2 with W = hat(phi) and W^2 = phi phi^T - t^2 I.
Matrix3d so3_polynomial(const Vector3d& phi, double t2, double d, double p, double q) {
  Matrix3d m;
  const double x = phi.x();
  const double y = phi.y();
  const double z = phi.z();
  m(0, 0) = d + q * (x * x - t2);
  m(1, 1) = d + q * (y * y - t2);
  m(2, 2) = d + q * (z * z - t2);
  m(0, 1) = q * x * y - p * z;
  m(1, 0) = q * x * y + p * z;
  m(0, 2) = q * x * z + p * y;
  m(2, 0) = q * x * z - p * y;
  m(1, 2) = q * y * z - p * x;
  m(2, 1) = q * y * z + p * x;
  return m;
}

// out += hat(c) M, column by column: column j gains c x m_j.
[[gnu::always_inline]] inline void add_hat_times(const Vector3d& c, const Matrix3d& M, Matrix3d& out) {
  const double* m = M.data();
  double* o = out.data();
  for (int j = 0; j < 3; ++j) {
    const double* mj = m + 3 * j;
    double* oj = o + 3 * j;
    oj[0] += c[1] * mj[2] - c[2] * mj[1];
    oj[1] += c[2] * mj[0] - c[0] * mj[2];
    oj[2] += c[0] * mj[1] - c[1] * mj[0];
  }
}

// M hat(v): row i is (m_i x v)^T.
Matrix3d times_hat(const Matrix3d& M, const Vector3d& v) {
  Matrix3d out;
  for (int i = 0; i < 3; ++i) {
    const double m0 = M(i, 0);
    const double m1 = M(i, 1);
    const double m2 = M(i, 2);
    out(i, 0) = m1 * v[2] - m2 * v[1];
    out(i, 1) = m2 * v[0] - m0 * v[2];
    out(i, 2) = m0 * v[1] - m1 * v[0];
  }
  return out;
}

}  // namespace

Eigen::Matrix3d double_integral_so3(const Eigen::Vector3d& phi) {
  const double t2 = phi.squaredNorm();
  const StepCoefficients k = step_coefficients(t2);
  return so3_polynomial(phi, t2, 0.5, k.b, k.c);
}

void ImuPreintegration::reset_state() {
  dt_ = 0.0;
  dR_.setIdentity();
  dv_.setZero();
  dp_.setZero();
  dv_dba_.setZero();
  dv_dbg_.setZero();
  dp_dba_.setZero();
  dp_dbg_.setZero();
  dR_dbg_left_.setZero();
  S_.setZero();
  X_.setZero();
  var_ba_ = 0.0;
  var_bg_ = 0.0;
}

void ImuPreintegration::integrate(const Eigen::Vector3d& accel_I, const Eigen::Vector3d& gyro_I, double dt) {
  assert(dt > 0.0);
  // A keyframe interval holds about seven samples: one allocation instead of a doubling sequence.
  if (samples_.capacity() == 0) samples_.reserve(16);
  samples_.push_back(Sample{accel_I, gyro_I, dt});
  propagate(samples_.back());
}

void ImuPreintegration::propagate(const Sample& smp) {
  const double dt = smp.dt;
  const double dt2 = dt * dt;
  const Vector3d a = smp.accel - bias_bar_.accel;
  const Vector3d phi = (smp.gyro - bias_bar_.gyro) * dt;
  // The sample is held over the step while the body keeps turning: integrating Exp(w tau) exactly gives
  // the left Jacobian Jl(phi) for velocity and N(phi) for position (Euler's I and I/2 to first order), so
  // a constant twist is integrated without discretization error. Exp, Jl and N share W and W^2.
  const double t2 = phi.squaredNorm();
  const StepCoefficients k = step_coefficients(t2);
  // With RW = dR W and RW2 = dR W^2 = (dR phi) phi^T - t^2 dR (W = hat(phi)), the new rotation and
  //   D = -dR Jl dt = -dt (dR + a RW + b RW2),  K = -dR N dt^2 = -dt^2 (dR / 2 + b RW + c RW2)
  // map the accelerometer bias error into velocity and position (and D the gyroscope bias error into the
  // left rotation error, as dR Exp Jr = dR Jl); c = D a and e = K a are minus this step's velocity and
  // position increments in i.
  const Matrix3d RW = times_hat(dR_, phi);
  const Vector3d Rphi = dR_ * phi;
  Matrix3d RW2 = Rphi * phi.transpose();
  RW2 -= t2 * dR_;
  Matrix3d D;
  Matrix3d K;
  Matrix3d dR_new;
  {
    const double d0 = -dt;
    const double d1 = -dt * k.a;
    const double d2 = -dt * k.b;
    const double k0 = -0.5 * dt2;
    const double k1 = -dt2 * k.b;
    const double k2 = -dt2 * k.c;
    const double* r = dR_.data();
    const double* rw = RW.data();
    const double* rw2 = RW2.data();
    double* pd = D.data();
    double* pk = K.data();
    double* pr = dR_new.data();
    for (int i = 0; i < 9; ++i) {
      pd[i] = d0 * r[i] + (d1 * rw[i] + d2 * rw2[i]);
      pk[i] = k0 * r[i] + (k1 * rw[i] + k2 * rw2[i]);
      pr[i] = r[i] + (k.s * rw[i] + k.a * rw2[i]);
    }
  }
  const Vector3d c = D * a;
  const Vector3d e = K * a;

  // The covariance (imu_covariance_step.hpp: the transition, the noise input and the kernel).
  ImuCovarianceStepInputs step;
  step.D = D.data();
  step.K = K.data();
  step.c = c;
  step.e = e;
  step.dt = dt;
  step.var_ba = var_ba_;
  step.var_bg = var_bg_;
  const double var_g = noise_.gyro_noise_density * noise_.gyro_noise_density / dt;
  const double var_a = noise_.accel_noise_density * noise_.accel_noise_density / dt;
  step.h_rot = 0.5 * (var_bg_ + var_g);
  step.h_acc = 0.5 * (var_ba_ + var_a);
  step.var_int = noise_.integration_noise_density * noise_.integration_noise_density * dt;
  imu_covariance_step(step, S_.data(), X_.data());
  var_ba_ += noise_.accel_bias_random_walk * noise_.accel_bias_random_walk * dt;
  var_bg_ += noise_.gyro_bias_random_walk * noise_.gyro_bias_random_walk * dt;

  // Bias Jacobians (Forster Appendix B, recursive form), from the Jacobians before the step: the right
  // form's -dR hat(Jl a) dR_dbg dt is hat(c) (dR dR_dbg), likewise with N and e for position. The
  // held-sample integrals depend on bg through phi too: d(Jl(phi) a)/d bg = hat(a) dt / 2 and
  // d(N(phi) a)/d bg = hat(a) dt / 6 to first order.
  const Matrix3d dR_hat_a = times_hat(dR_, a);
  dp_dbg_ += dv_dbg_ * dt + dR_hat_a * (dt2 * dt2 / 6.0);
  add_hat_times(e, dR_dbg_left_, dp_dbg_);
  dv_dbg_ += dR_hat_a * (0.5 * dt2);
  add_hat_times(c, dR_dbg_left_, dv_dbg_);
  dp_dba_ += dv_dba_ * dt + K;
  dv_dba_ += D;
  dR_dbg_left_ += D;  // dR' dR_dbg' = dR' (Exp^T dR_dbg - Jr dt) = dR dR_dbg - dR Jl dt

  // Increments (Forster Eq. 35 with the exact step), position first, it uses the old v: dR N a dt^2 = -e,
  // dR Jl a dt = -c.
  dp_ += dv_ * dt - e;
  dv_ -= c;
  // A product of rotations stays orthonormal to rounding over a window's few hundred samples.
  dR_ = dR_new;
  dt_ += dt;
}

Matrix15 ImuPreintegration::covariance() const {
  // Sigma = T^-1 Sigma_left T^-T with T = diag(dR, I, I, I, I): the rotation rows and columns by dR^T.
  Matrix15 P = Matrix15::Zero();
  P.topLeftCorner<9, 9>() = S_.topRows<9>();
  P.block<9, 6>(0, 9) = X_.topRows<9>();
  const Matrix3d Rt = dR_.transpose();
  const Matrix3d R00 = Rt * S_.block<3, 3>(0, 0) * dR_;
  P.block<3, 3>(0, 0) = 0.5 * (R00 + R00.transpose());
  P.block<3, 12>(0, 3) = (Rt * P.block<3, 12>(0, 3)).eval();
  P.block<12, 3>(3, 0) = P.block<3, 12>(0, 3).transpose();
  P.block<6, 9>(9, 0) = P.block<9, 6>(0, 9).transpose();
  P.block<3, 3>(9, 9).diagonal().setConstant(var_ba_);
  P.block<3, 3>(12, 12).diagonal().setConstant(var_bg_);
  return P;
}

void ImuPreintegration::reintegrate(const ImuBias& bias_bar) {
  bias_bar_ = bias_bar;
  reset_state();
  for (const Sample& s : samples_) propagate(s);
}

void ImuPreintegration::append(const ImuPreintegration& next) {
  for (const Sample& s : next.samples_) {
    samples_.push_back(s);
    propagate(s);
  }
}

Eigen::Matrix3d ImuPreintegration::corrected_delta_R(const ImuBias& bias) const {
  return dR_ * exp_so3(dR_dbg() * (bias.gyro - bias_bar_.gyro));
}

Eigen::Vector3d ImuPreintegration::corrected_delta_v(const ImuBias& bias) const {
  return dv_ + dv_dba_ * (bias.accel - bias_bar_.accel) + dv_dbg_ * (bias.gyro - bias_bar_.gyro);
}

Eigen::Vector3d ImuPreintegration::corrected_delta_p(const ImuBias& bias) const {
  return dp_ + dp_dba_ * (bias.accel - bias_bar_.accel) + dp_dbg_ * (bias.gyro - bias_bar_.gyro);
}

}  // namespace plumbline::estimation
