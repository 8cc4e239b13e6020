#include "core/estimation/imu_preintegration.hpp"

#include <cassert>
#include <cmath>

#include "core/geometry/so3.hpp"

namespace plumbline::estimation {

using geometry::exp_so3;
using geometry::hat;
using geometry::right_jacobian_so3;

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Below this angle so3.cpp's closed-form coefficients give way to their series (the same threshold and
// series, so the step functions here equal exp_so3, right_jacobian_so3 and left_jacobian_so3).
constexpr double kSmallAngle = 1e-4;

// Exp(phi), Jr(phi), Jl(phi) and N(phi) of one step from one sine and cosine:
//   Exp = I + s W + a W^2,  Jr = I - a W + b W^2,  Jl = I + a W + b W^2,  N = I/2 + b W + c W^2
// with W = hat(phi), s = sin t / t, a = (1 - cos t)/t^2, b = (t - sin t)/t^3, c = (t^2/2 - 1 + cos t)/t^4.
struct StepFunctions {
  Matrix3d exp;
  Matrix3d Jr;
  Matrix3d Jl;
  Matrix3d N;
};

StepFunctions step_functions(const Vector3d& phi) {
  const double t2 = phi.squaredNorm();
  const double t = std::sqrt(t2);
  double s;
  double a;
  double b;
  double nb;  // N's coefficients as double_integral_so3 has them (its own series threshold)
  double nc;
  if (t < kSmallAngle) {
    s = 1.0 - t2 / 6.0 + t2 * t2 / 120.0;
    a = 0.5 - t2 / 24.0 + t2 * t2 / 720.0;
    b = 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0;
    nb = 1.0 / 6.0 - t2 / 120.0;
    nc = 1.0 / 24.0 - t2 / 720.0;
  } else {
    const double sin_t = std::sin(t);
    const double cos_t = std::cos(t);
    s = sin_t / t;
    a = (1.0 - cos_t) / t2;
    b = (t - sin_t) / (t2 * t);
    if (t2 < 1e-6) {
      nb = 1.0 / 6.0 - t2 / 120.0;
      nc = 1.0 / 24.0 - t2 / 720.0;
    } else {
      nb = b;
      nc = (0.5 * t2 - 1.0 + cos_t) / (t2 * t2);
    }
  }
  const Matrix3d W = hat(phi);
  // W^2 = phi phi^T - t^2 I.
  Matrix3d W2 = phi * phi.transpose();
  W2.diagonal().array() -= t2;
  StepFunctions f;
  f.exp = s * W + a * W2;
  f.exp.diagonal().array() += 1.0;
  f.Jl = a * W + b * W2;
  f.Jr = b * W2 - a * W;
  f.Jr.diagonal().array() += 1.0;
  f.Jl.diagonal().array() += 1.0;
  f.N = nb * W + nc * W2;
  f.N.diagonal().array() += 0.5;
  return f;
}

// M hat(v), row by row: row i of M hat(v) is (m_i x v)^T.
Matrix3d times_hat(const Matrix3d& M, const Vector3d& v) {
  Matrix3d out;
  for (int i = 0; i < 3; ++i) {
    const Vector3d m = M.row(i).transpose();
    out.row(i) = m.cross(v).transpose();
  }
  return out;
}

// 3 x 3 kernels on column-major storage, written out so the compiler unrolls and schedules them (Eigen's
// fixed 3 x 3 products go through 2-wide packets that do not fit 3 rows and are not inlined here).
// out = X Y (+ out when Add), with X or Y transposed as asked.
template <bool Add, bool TransposeY>
[[gnu::always_inline]] inline void mm(const Matrix3d& X, const Matrix3d& Y, Matrix3d& out) {
  const double* x = X.data();
  const double* y = Y.data();
  double r[9];
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) {
      double acc = 0.0;
      for (int k = 0; k < 3; ++k) acc += x[i + 3 * k] * (TransposeY ? y[j + 3 * k] : y[k + 3 * j]);
      r[i + 3 * j] = acc;
    }
  }
  double* o = out.data();
  for (int i = 0; i < 9; ++i) o[i] = Add ? o[i] + r[i] : r[i];
}
inline void mul(const Matrix3d& X, const Matrix3d& Y, Matrix3d& out) { mm<false, false>(X, Y, out); }
inline void mul_add(const Matrix3d& X, const Matrix3d& Y, Matrix3d& out) { mm<true, false>(X, Y, out); }
inline void mul_t(const Matrix3d& X, const Matrix3d& Y, Matrix3d& out) { mm<false, true>(X, Y, out); }
inline void mul_add_t(const Matrix3d& X, const Matrix3d& Y, Matrix3d& out) { mm<true, true>(X, Y, out); }

}  // namespace

void ImuPreintegration::integrate(const Eigen::Vector3d& accel_I, const Eigen::Vector3d& gyro_I, double dt) {
  assert(dt > 0.0);
  // A keyframe interval holds about seven samples: one allocation instead of a doubling sequence.
  if (samples_.capacity() == 0) samples_.reserve(16);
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
  const Vector3d a = s.accel - bias_bar_.accel;
  const Vector3d w = s.gyro - bias_bar_.gyro;
  const Vector3d phi = w * dt;
  // The sample is held over the step while the body keeps turning: integrating Exp(w tau) exactly gives
  // the left Jacobian for velocity and N(phi) for position (Euler's I and I/2 to first order), so a
  // constant twist is integrated without discretization error.
  const StepFunctions f = step_functions(phi);
  const Matrix3d& Jr = f.Jr;
  Matrix3d dR_H1;
  Matrix3d dR_H2;
  dR_H1.noalias() = dR_.lazyProduct(f.Jl);
  dR_H2.noalias() = dR_.lazyProduct(f.N);
  Vector3d a1;
  Vector3d a2;
  a1.noalias() = f.Jl * a;
  a2.noalias() = f.N * a;
  const Matrix3d dR_hat_a1 = times_hat(dR_, a1);
  const Matrix3d dR_hat_a2 = times_hat(dR_, a2);

  // Covariance, Sigma <- F Sigma F^T + G Q G^T, by 3 x 3 blocks (index 0 rotation, 1 velocity,
  // 2 position, 3 accelerometer bias, 4 gyroscope bias). The error-state transition (Forster Eq. 62
  // extended by the bias errors) is
  //   F = [ A  0    0  0  B ]     A = dR_step^T,          B = -Jr dt
  //       [ C  I    0  D  0 ]     C = -dR hat(H1 a) dt,   D = -dR H1 dt
  //       [ E  I dt I  K  0 ]     E = -dR hat(H2 a) dt^2, K = -dR H2 dt^2
  //       [ 0  0    0  I  0 ]
  //       [ 0  0    0  0  I ]
  // so the bias rows of F Sigma are Sigma's own, T = (F Sigma) needs only its first three block rows, and
  // the new Sigma = T F^T is formed block by block on and above the diagonal, then mirrored. The noise
  // input G Q G^T adds gyro white noise through Jr dt on the rotation block, accelerometer white noise
  // through [0; dR H1 dt; dR H2 dt^2] on the velocity-position blocks, the integration noise on position
  // and the random walks on the bias blocks (tests: equal to the dense formula to 1e-12).
  const Matrix3d A = f.exp.transpose();
  const Matrix3d B = -dt * Jr;
  const Matrix3d C = -dt * dR_hat_a1;
  const Matrix3d D = -dt * dR_H1;
  const Matrix3d E = -dt2 * dR_hat_a2;
  const Matrix3d K = -dt2 * dR_H2;
  // The bias-bias blocks only ever grow by the random walk: Sigma_33 = s_a I, Sigma_44 = s_g I and
  // Sigma_34 = 0 exactly, which removes their products.
  const double s_a = cov_(9, 9);
  const double s_g = cov_(12, 12);
  Matrix3d P[3][5];  // the first three block rows of Sigma
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 5; ++j) P[i][j] = cov_.block<3, 3>(3 * i, 3 * j);
  }
  Matrix3d T[3][5];  // the first three block rows of F Sigma
  for (int j = 0; j < 3; ++j) {
    // Sigma_3j = Sigma_j3^T, Sigma_4j = Sigma_j4^T.
    const Matrix3d P3j = P[j][3].transpose();
    const Matrix3d P4j = P[j][4].transpose();
    mul(A, P[0][j], T[0][j]);
    mul_add(B, P4j, T[0][j]);
    T[1][j] = P[1][j];
    mul_add(C, P[0][j], T[1][j]);
    mul_add(D, P3j, T[1][j]);
    T[2][j] = P[2][j] + dt * P[1][j];
    mul_add(E, P[0][j], T[2][j]);
    mul_add(K, P3j, T[2][j]);
  }
  mul(A, P[0][3], T[0][3]);
  T[1][3] = P[1][3] + s_a * D;
  mul_add(C, P[0][3], T[1][3]);
  T[2][3] = P[2][3] + dt * P[1][3] + s_a * K;
  mul_add(E, P[0][3], T[2][3]);
  T[0][4] = s_g * B;
  mul_add(A, P[0][4], T[0][4]);
  T[1][4] = P[1][4];
  mul_add(C, P[0][4], T[1][4]);
  T[2][4] = P[2][4] + dt * P[1][4];
  mul_add(E, P[0][4], T[2][4]);
  // Noise input: gyro, accel white noise (discrete variance sigma^2/dt), then the bias random walks.
  const double var_g = noise_.gyro_noise_density * noise_.gyro_noise_density / dt;
  const double var_a = noise_.accel_noise_density * noise_.accel_noise_density / dt;
  const double var_bg = noise_.gyro_bias_random_walk * noise_.gyro_bias_random_walk * dt;
  const double var_ba = noise_.accel_bias_random_walk * noise_.accel_bias_random_walk * dt;
  const double var_int = noise_.integration_noise_density * noise_.integration_noise_density * dt;
  Matrix3d N[3][3];  // the new rotation-velocity-position blocks, on and above the diagonal
  Matrix3d JrJrT;
  mul_t(Jr, Jr, JrJrT);
  N[0][0] = (var_g * dt2) * JrJrT;
  mul_add_t(T[0][0], A, N[0][0]);
  mul_add_t(T[0][4], B, N[0][0]);
  for (int i = 0; i < 2; ++i) {
    N[i][1] = T[i][1];
    mul_add_t(T[i][0], C, N[i][1]);
    mul_add_t(T[i][3], D, N[i][1]);
  }
  for (int i = 0; i < 3; ++i) {
    N[i][2] = T[i][2] + dt * T[i][1];
    mul_add_t(T[i][0], E, N[i][2]);
    mul_add_t(T[i][3], K, N[i][2]);
  }
  Matrix3d H11;
  Matrix3d H12;
  Matrix3d H22;
  mul_t(dR_H1, dR_H1, H11);
  mul_t(dR_H1, dR_H2, H12);
  mul_t(dR_H2, dR_H2, H22);
  N[1][1] += (var_a * dt2) * H11;
  N[1][2] += (var_a * dt2 * dt) * H12;
  N[2][2] += (var_a * dt2 * dt2) * H22;
  N[2][2].diagonal().array() += var_int;
  for (int i = 0; i < 3; ++i) N[i][i] = (0.5 * (N[i][i] + N[i][i].transpose())).eval();  // exactly symmetric
  for (int i = 0; i < 3; ++i) {
    for (int j = i; j < 3; ++j) {
      cov_.block<3, 3>(3 * i, 3 * j) = N[i][j];
      if (j != i) cov_.block<3, 3>(3 * j, 3 * i) = N[i][j].transpose();
    }
    for (int j = 3; j < 5; ++j) {
      cov_.block<3, 3>(3 * i, 3 * j) = T[i][j];
      cov_.block<3, 3>(3 * j, 3 * i) = T[i][j].transpose();
    }
  }
  cov_.block<3, 3>(9, 9).diagonal().array() += var_ba;
  cov_.block<3, 3>(12, 12).diagonal().array() += var_bg;

  // Bias Jacobians (Forster Appendix B, recursive form): position first, it uses the old v and R terms.
  dp_dba_ += dv_dba_ * dt - dR_H2 * dt2;
  // The held-sample integrals depend on bg through phi too: d(Jl(phi) a)/d bg = hat(a) dt / 2 and
  // d(N(phi) a)/d bg = hat(a) dt / 6 to first order.
  const Matrix3d dR_hat_a = times_hat(dR_, a);
  dp_dbg_ += dv_dbg_ * dt + dR_hat_a * (dt2 * dt2 / 6.0);
  dp_dbg_.noalias() -= (dt2 * dR_hat_a2).lazyProduct(dR_dbg_);
  dv_dba_ -= dR_H1 * dt;
  dv_dbg_ += dR_hat_a * (0.5 * dt2);
  dv_dbg_.noalias() -= (dt * dR_hat_a1).lazyProduct(dR_dbg_);
  const Matrix3d dR_dbg_old = dR_dbg_;
  dR_dbg_.noalias() = A.lazyProduct(dR_dbg_old);
  dR_dbg_ -= Jr * dt;

  // Increments (Forster Eq. 35 with the exact step), position first for the same reason.
  dp_ += dv_ * dt;
  dp_.noalias() += dR_ * (a2 * dt2);
  dv_.noalias() += dR_ * (a1 * dt);
  // A product of rotations stays orthonormal to rounding over a window's few hundred samples.
  const Matrix3d dR_old = dR_;
  dR_.noalias() = dR_old.lazyProduct(f.exp);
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
