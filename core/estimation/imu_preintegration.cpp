#include "core/estimation/imu_preintegration.hpp"

#include <cassert>
#include <cmath>
#include <cstring>

#include "core/geometry/so3.hpp"

namespace plumbline::estimation {

using geometry::exp_so3;
using geometry::hat;

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

// Two doubles as one vector (GCC/Clang vector extension; SSE2 or NEON, or scalar code elsewhere).
typedef double Pair __attribute__((vector_size(16)));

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
  // blocks. With Sxx = S, Sxb = X, Sbb = diag(var_ba I, var_bg I), F = [I + L, Fxb; 0, I] and
  // Qb = diag((var_ba + var_a) I, (var_bg + var_g) I) (the white noises enter through Fxb's columns too):
  //   X' = Z + Fxb Sbb,  Z = (I + L) X,
  //   S' = S + V + V^T + L V^T + W + W^T + var_int I_p,  V = L S,  W = M Fxb^T,  M = Z + Fxb Qb / 2
  // ((I + L) S (I + L)^T = S + V + V^T + L S L^T, and Z Fxb^T + Fxb Z^T + Fxb (Sbb + Qb) Fxb^T =
  // W + W^T). S being symmetric, V^T = S L^T and W are combinations of the columns of S and M: whole
  // 10-row columns (tests: equal to the dense right-error formula to 1e-12).
  const double var_g = noise_.gyro_noise_density * noise_.gyro_noise_density / dt;
  const double var_a = noise_.accel_noise_density * noise_.accel_noise_density / dt;
  const double var_int = noise_.integration_noise_density * noise_.integration_noise_density * dt;
  const double h_rot = 0.5 * (var_bg_ + var_g);
  const double h_acc = 0.5 * (var_ba_ + var_a);
  // Column-major storage, 10 rows a column (the last one padding): column j of S is S + 10 j.
  const double* S = S_.data();
  double* X = X_.data();
  const double* d = D.data();  // D(r, k) = d[r + 3 k]
  const double* kk = K.data();
  // Z = (I + L) X column by column (in registers), M = Z + Fxb Qb / 2 and X' = Z + Fxb Sbb from it.
  alignas(16) double M[60];
  for (int q = 0; q < 6; ++q) {
    double* x = X + 10 * q;
    double* m = M + 10 * q;
    double z[9];
    z[0] = x[0];
    z[1] = x[1];
    z[2] = x[2];
    z[3] = x[3] + (c[1] * x[2] - c[2] * x[1]);
    z[4] = x[4] + (c[2] * x[0] - c[0] * x[2]);
    z[5] = x[5] + (c[0] * x[1] - c[1] * x[0]);
    z[6] = x[6] + dt * x[3] + (e[1] * x[2] - e[2] * x[1]);
    z[7] = x[7] + dt * x[4] + (e[2] * x[0] - e[0] * x[2]);
    z[8] = x[8] + dt * x[5] + (e[0] * x[1] - e[1] * x[0]);
    if (q < 3) {  // accelerometer bias: Fxb's column block is [0; D; K]
      for (int r = 0; r < 3; ++r) {
        m[r] = z[r];
        x[r] = z[r];
        m[3 + r] = z[3 + r] + h_acc * d[r + 3 * q];
        x[3 + r] = z[3 + r] + var_ba_ * d[r + 3 * q];
        m[6 + r] = z[6 + r] + h_acc * kk[r + 3 * q];
        x[6 + r] = z[6 + r] + var_ba_ * kk[r + 3 * q];
      }
    } else {  // gyroscope bias: [D; 0; 0]
      for (int r = 0; r < 3; ++r) {
        m[r] = z[r] + h_rot * d[r + 3 * (q - 3)];
        x[r] = z[r] + var_bg_ * d[r + 3 * (q - 3)];
      }
      for (int r = 3; r < 9; ++r) {
        m[r] = z[r];
        x[r] = z[r];
      }
    }
    m[9] = 0.0;
  }
  // U = V^T + W by whole columns: V^T's column 3 + m is sum_k hat(c)_mk S_k (6 + m: dt S_{3+m} +
  // sum_k hat(e)_mk S_k), its first three columns zero; W's columns are [M_g D^T, M_a D^T, M_a K^T].
  alignas(16) double U[90];
  alignas(16) double Vt[60];  // V^T's columns 3..8
  const double* S0 = S;
  const double* S1 = S + 10;
  const double* S2 = S + 20;
  const double* Ma0 = M;
  const double* Ma1 = M + 10;
  const double* Ma2 = M + 20;
  const double* Mg0 = M + 30;
  const double* Mg1 = M + 40;
  const double* Mg2 = M + 50;
  for (int r = 0; r < 10; ++r) {
    Vt[r] = c[1] * S2[r] - c[2] * S1[r];
    Vt[10 + r] = c[2] * S0[r] - c[0] * S2[r];
    Vt[20 + r] = c[0] * S1[r] - c[1] * S0[r];
    Vt[30 + r] = dt * S[30 + r] + (e[1] * S2[r] - e[2] * S1[r]);
    Vt[40 + r] = dt * S[40 + r] + (e[2] * S0[r] - e[0] * S2[r]);
    Vt[50 + r] = dt * S[50 + r] + (e[0] * S1[r] - e[1] * S0[r]);
  }
  // L V^T (symmetric) lives in rows 3..8 of columns 3..8 (L's first block row and V^T's first three
  // columns are zero); half of it joins U there, so that S' = S + (U + U^T) + var_int I_p, element by
  // element the same sum for (i, j) and (j, i): exactly symmetric as S is.
  const double hdt = 0.5 * dt;
  const Vector3d hc = 0.5 * c;
  const Vector3d he = 0.5 * e;
  auto half_lvt = [&](const double* v, double* h) {  // rows 3..8 of (L V^T) / 2 for the V^T column v
    h[0] = hc[1] * v[2] - hc[2] * v[1];
    h[1] = hc[2] * v[0] - hc[0] * v[2];
    h[2] = hc[0] * v[1] - hc[1] * v[0];
    h[3] = hdt * v[3] + (he[1] * v[2] - he[2] * v[1]);
    h[4] = hdt * v[4] + (he[2] * v[0] - he[0] * v[2]);
    h[5] = hdt * v[5] + (he[0] * v[1] - he[1] * v[0]);
  };
  for (int j = 0; j < 3; ++j) {
    const double dj0 = d[j];
    const double dj1 = d[j + 3];
    const double dj2 = d[j + 6];
    const double kj0 = kk[j];
    const double kj1 = kk[j + 3];
    const double kj2 = kk[j + 6];
    double hv[10] = {};
    double hp[10] = {};
    half_lvt(Vt + 10 * j, hv + 3);
    half_lvt(Vt + 10 * (3 + j), hp + 3);
    for (int r = 0; r < 10; ++r) {
      U[10 * j + r] = dj0 * Mg0[r] + dj1 * Mg1[r] + dj2 * Mg2[r];
      U[10 * (3 + j) + r] = (Vt[10 * j + r] + hv[r]) + (dj0 * Ma0[r] + dj1 * Ma1[r] + dj2 * Ma2[r]);
      U[10 * (6 + j) + r] = (Vt[10 * (3 + j) + r] + hp[r]) + (kj0 * Ma0[r] + kj1 * Ma1[r] + kj2 * Ma2[r]);
    }
  }
  // By pairs of rows (U^T's pair gathered from a row of U), stored as whole pairs: S is read back by
  // pairs in the next step.
  double* Sw = S_.data();
  for (int j = 0; j < 9; ++j) {
    double* sj = Sw + 10 * j;
    const double* uj = U + 10 * j;
    for (int i = 0; i < 8; i += 2) {
      Pair s;
      Pair u;
      std::memcpy(&s, sj + i, sizeof(Pair));
      std::memcpy(&u, uj + i, sizeof(Pair));
      const Pair ut = {U[j + 10 * i], U[j + 10 * (i + 1)]};
      s += u + ut;
      std::memcpy(sj + i, &s, sizeof(Pair));
    }
    sj[8] += uj[8] + U[j + 80];
  }
  for (int i = 6; i < 9; ++i) Sw[i + 10 * i] += var_int;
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
