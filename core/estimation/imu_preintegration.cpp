#include "core/estimation/imu_preintegration.hpp"

#include <cassert>
#include <cmath>

#include "core/geometry/so3.hpp"

namespace plumbline::estimation {

using geometry::exp_so3;
using geometry::hat;

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Below this angle the four coefficients below are their Taylor series in t^2 through t^8, whose first
// omitted term is below 3e-18 relative there (no sine, cosine or square root; the closed forms lose
// digits to cancellation at small angles, c's as eps / t^2 absolute).
constexpr double kSeriesAngle2 = 1e-2;  // t^2, t = 0.1 rad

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
    k.s = 1.0 + t2 * (-1.0 / 6 + t2 * (1.0 / 120 + t2 * (-1.0 / 5040 + t2 * (1.0 / 362880))));
    k.a = 0.5 + t2 * (-1.0 / 24 + t2 * (1.0 / 720 + t2 * (-1.0 / 40320 + t2 * (1.0 / 3628800))));
    k.b = 1.0 / 6 + t2 * (-1.0 / 120 + t2 * (1.0 / 5040 + t2 * (-1.0 / 362880 + t2 * (1.0 / 39916800))));
    k.c = 1.0 / 24 + t2 * (-1.0 / 720 + t2 * (1.0 / 40320 + t2 * (-1.0 / 3628800 + t2 * (1.0 / 479001600))));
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

// 3 x 3 kernels on column-major storage, written out so the compiler unrolls and schedules them (Eigen's
// fixed 3 x 3 products go through 2-wide packets that do not fit 3 rows and are not inlined here).
// out = X Y (+ out when Add), with Y transposed when asked.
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
[[gnu::always_inline]] inline void mul(const Matrix3d& X, const Matrix3d& Y, Matrix3d& out) {
  mm<false, false>(X, Y, out);
}
[[gnu::always_inline]] inline void mul_t(const Matrix3d& X, const Matrix3d& Y, Matrix3d& out) {
  mm<false, true>(X, Y, out);
}
[[gnu::always_inline]] inline void mul_add_t(const Matrix3d& X, const Matrix3d& Y, Matrix3d& out) {
  mm<true, true>(X, Y, out);
}
// out = X^T Y.
[[gnu::always_inline]] inline void tmul(const Matrix3d& X, const Matrix3d& Y, Matrix3d& out) {
  const double* x = X.data();
  const double* y = Y.data();
  double* o = out.data();
  for (int j = 0; j < 3; ++j) {
    for (int i = 0; i < 3; ++i) {
      o[i + 3 * j] = x[3 * i] * y[3 * j] + x[3 * i + 1] * y[3 * j + 1] + x[3 * i + 2] * y[3 * j + 2];
    }
  }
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

// out += M hat(c)^T, row by row: row i gains (c x m_i)^T, m_i the i-th row of M.
[[gnu::always_inline]] inline void add_times_hat_t(const Matrix3d& M, const Vector3d& c, Matrix3d& out) {
  for (int i = 0; i < 3; ++i) {
    const double m0 = M(i, 0);
    const double m1 = M(i, 1);
    const double m2 = M(i, 2);
    out(i, 0) += c[1] * m2 - c[2] * m1;
    out(i, 1) += c[2] * m0 - c[0] * m2;
    out(i, 2) += c[0] * m1 - c[1] * m0;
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
  dR_dbg_.setZero();
  dv_dba_.setZero();
  dv_dbg_.setZero();
  dp_dba_.setZero();
  dp_dbg_.setZero();
  dR_dbg_left_.setZero();
  for (auto& row : S_) {
    for (Matrix3d& m : row) m.setZero();
  }
  for (auto& row : X_) {
    for (Matrix3d& m : row) m.setZero();
  }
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
  const Matrix3d Exp = so3_polynomial(phi, t2, 1.0, k.s, k.a);
  const Matrix3d H1 = so3_polynomial(phi, t2, -dt, -dt * k.a, -dt * k.b);        // -Jl dt
  const Matrix3d H2 = so3_polynomial(phi, t2, -0.5 * dt2, -dt2 * k.b, -dt2 * k.c);  // -N dt^2
  // D = -dR Jl dt and K = -dR N dt^2 map the accelerometer bias error into velocity and position (and
  // D the gyroscope bias error into the left rotation error, as dR Exp Jr = dR Jl); c = D a and e = K a
  // are minus this step's velocity and position increments in i.
  Matrix3d D;
  Matrix3d K;
  mul(dR_, H1, D);
  mul(dR_, H2, K);
  const Vector3d c = D * a;
  const Vector3d e = K * a;

  // Covariance with the rotation error on the left, by 3 x 3 blocks (0 rotation, 1 velocity,
  // 2 position, 3 accelerometer bias, 4 gyroscope bias). The error-state transition is
  //   F = [ I        0    0  0  D ]
  //       [ hat(c)   I    0  D  0 ]
  //       [ hat(e)   I dt I  K  0 ]
  //       [ 0        0    0  I  0 ]
  //       [ 0        0    0  0  I ]
  // (the right-error form's Exp^T, -dR hat(Jl a) dt and -dR hat(N a) dt^2 conjugated by dR; its -Jr dt
  // rotated by the new dR is D), and the noise input G Q G^T is var_g D D^T on the rotation block,
  // var_a [D; K] [D; K]^T on velocity-position, var_int I on position and the random walks on the bias
  // blocks. With Sxx = S, Sxb = X, Sbb = diag(var_ba I, var_bg I) and F = [Fxx Fxb; 0 I]:
  //   X' = Z + Fxb Sbb,  Z = Fxx X
  //   S' = Fxx S Fxx^T + Z Fxb^T + (Z Fxb^T)^T + Fxb Sbb Fxb^T + Q
  // (tests: equal to the dense right-error formula to 1e-12).
  Matrix3d Z[3][2];
  for (int q = 0; q < 2; ++q) {
    Z[0][q] = X_[0][q];
    Z[1][q] = X_[1][q];
    add_hat_times(c, X_[0][q], Z[1][q]);
    Z[2][q] = X_[2][q] + dt * X_[1][q];
    add_hat_times(e, X_[0][q], Z[2][q]);
  }
  // T = Fxx S (block rows 1 and 2 change), then N = T Fxx^T on and above the diagonal.
  Matrix3d T1[3];
  Matrix3d T2[3];
  for (int j = 0; j < 3; ++j) {
    T1[j] = S_[1][j];
    add_hat_times(c, S_[0][j], T1[j]);
    T2[j] = S_[2][j] + dt * S_[1][j];
    add_hat_times(e, S_[0][j], T2[j]);
  }
  const Matrix3d* T[3] = {S_[0], T1, T2};
  Matrix3d N[3][3];
  N[0][0] = T[0][0];
  for (int i = 0; i < 2; ++i) {
    N[i][1] = T[i][1];
    add_times_hat_t(T[i][0], c, N[i][1]);
  }
  for (int i = 0; i < 3; ++i) {
    N[i][2] = T[i][2] + dt * T[i][1];
    add_times_hat_t(T[i][0], e, N[i][2]);
  }
  // W = Z Fxb^T: block columns [Z_g D^T, Z_a D^T, Z_a K^T]; S' gains W + W^T.
  Matrix3d W[3][3];
  for (int i = 0; i < 3; ++i) {
    mul_t(Z[i][1], D, W[i][0]);
    mul_t(Z[i][0], D, W[i][1]);
    mul_t(Z[i][0], K, W[i][2]);
  }
  // Noise input: gyro, accel white noise (discrete variance sigma^2/dt), then the bias random walks.
  const double var_g = noise_.gyro_noise_density * noise_.gyro_noise_density / dt;
  const double var_a = noise_.accel_noise_density * noise_.accel_noise_density / dt;
  const double var_int = noise_.integration_noise_density * noise_.integration_noise_density * dt;
  Matrix3d DDt;
  Matrix3d DKt;
  Matrix3d KKt;
  mul_t(D, D, DDt);
  mul_t(D, K, DKt);
  mul_t(K, K, KKt);
  const double q_rot = var_bg_ + var_g;  // Fxb Sbb Fxb^T and Q together
  const double q_acc = var_ba_ + var_a;
  N[0][0] += q_rot * DDt;
  N[1][1] += q_acc * DDt;
  N[1][2] += q_acc * DKt;
  N[2][2] += q_acc * KKt;
  N[2][2].diagonal().array() += var_int;
  for (int i = 0; i < 3; ++i) {
    for (int j = i; j < 3; ++j) N[i][j] += W[i][j] + W[j][i].transpose();
  }
  for (int i = 0; i < 3; ++i) {
    N[i][i] = (0.5 * (N[i][i] + N[i][i].transpose())).eval();  // exactly symmetric
    S_[i][i] = N[i][i];
    for (int j = i + 1; j < 3; ++j) {
      S_[i][j] = N[i][j];
      S_[j][i] = N[i][j].transpose();
    }
  }
  X_[0][0] = Z[0][0];
  X_[0][1] = Z[0][1] + var_bg_ * D;
  X_[1][0] = Z[1][0] + var_ba_ * D;
  X_[1][1] = Z[1][1];
  X_[2][0] = Z[2][0] + var_ba_ * K;
  X_[2][1] = Z[2][1];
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
  const Matrix3d dR_old = dR_;
  mul(dR_old, Exp, dR_);
  tmul(dR_, dR_dbg_left_, dR_dbg_);
  dt_ += dt;
}

Matrix15 ImuPreintegration::covariance() const {
  // Sigma = T^-1 Sigma_left T^-T with T = diag(dR, I, I, I, I): the rotation rows and columns by dR^T.
  Matrix15 P = Matrix15::Zero();
  Matrix3d R00;
  {
    Matrix3d RtS;
    tmul(dR_, S_[0][0], RtS);
    mul(RtS, dR_, R00);
  }
  P.block<3, 3>(0, 0) = 0.5 * (R00 + R00.transpose());
  for (int j = 1; j < 3; ++j) {
    Matrix3d R0j;
    tmul(dR_, S_[0][j], R0j);
    P.block<3, 3>(0, 3 * j) = R0j;
    P.block<3, 3>(3 * j, 0) = R0j.transpose();
  }
  for (int i = 1; i < 3; ++i) {
    for (int j = 1; j < 3; ++j) P.block<3, 3>(3 * i, 3 * j) = S_[i][j];
  }
  for (int q = 0; q < 2; ++q) {
    Matrix3d X0;
    tmul(dR_, X_[0][q], X0);
    P.block<3, 3>(0, 9 + 3 * q) = X0;
    P.block<3, 3>(9 + 3 * q, 0) = X0.transpose();
    for (int i = 1; i < 3; ++i) {
      P.block<3, 3>(3 * i, 9 + 3 * q) = X_[i][q];
      P.block<3, 3>(9 + 3 * q, 3 * i) = X_[i][q].transpose();
    }
  }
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
  return dR_ * exp_so3(dR_dbg_ * (bias.gyro - bias_bar_.gyro));
}

Eigen::Vector3d ImuPreintegration::corrected_delta_v(const ImuBias& bias) const {
  return dv_ + dv_dba_ * (bias.accel - bias_bar_.accel) + dv_dbg_ * (bias.gyro - bias_bar_.gyro);
}

Eigen::Vector3d ImuPreintegration::corrected_delta_p(const ImuBias& bias) const {
  return dp_ + dp_dba_ * (bias.accel - bias_bar_.accel) + dp_dbg_ * (bias.gyro - bias_bar_.gyro);
}

}  // namespace plumbline::estimation
