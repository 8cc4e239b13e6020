// Preintegration against closed-form motion, its bias Jacobians against re-integration, and its
// covariance against a Monte Carlo estimate.
#include "core/estimation/imu_preintegration.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "core/geometry/so3.hpp"
#include "tests/support/random_samples.hpp"

namespace plumbline::estimation {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kDt = 0.005;

double symmetry_gap(const Matrix15& P) { return (P - P.transpose()).cwiseAbs().maxCoeff(); }

ImuNoiseParams noise_free() {
  ImuNoiseParams p;
  p.integration_noise_density = 0.0;
  return p;
}

TEST(ImuPreintegration, ConstantYawRateGivesYawEqualsRateTimesTime) {
  ImuPreintegration pre(noise_free(), ImuBias{});
  const double w = 0.7;
  for (int k = 0; k < 200; ++k) pre.integrate(Vector3d::Zero(), Vector3d(0, 0, w), kDt);
  EXPECT_NEAR(pre.dt(), 1.0, 1e-12);
  const Vector3d phi = geometry::log_so3(pre.delta_R());
  EXPECT_NEAR((phi - Vector3d(0, 0, w * 1.0)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(pre.delta_v().norm(), 0.0, 1e-12);
  EXPECT_NEAR(pre.delta_p().norm(), 0.0, 1e-12);
}

TEST(ImuPreintegration, ConstantAccelerationGivesQuadraticPosition) {
  ImuPreintegration pre(noise_free(), ImuBias{});
  const Vector3d a(0.3, -0.2, 0.1);
  for (int k = 0; k < 400; ++k) pre.integrate(a, Vector3d::Zero(), kDt);
  const double t = pre.dt();
  EXPECT_NEAR((pre.delta_v() - a * t).norm(), 0.0, 1e-9);
  EXPECT_NEAR((pre.delta_p() - 0.5 * a * t * t).norm(), 0.0, 1e-9);
}

TEST(ImuPreintegration, ConstantTwistCircleClosesOnItself) {
  // Body moving on a circle of radius r at speed s with its x axis along the velocity: in I the rate is
  // (0, 0, s/r) and the centripetal specific force (0, s^2/r, 0); with v_0 = (s, 0, 0) in I(0):
  //   dR = Rz(w t), dv = v(t) - v(0), dp = p(t) - p(0) - v(0) t  (gravity excluded, it is not sensed here).
  const double r = 0.25;
  const double s = 0.05;
  const double w = s / r;
  const double T = 2.0;
  const int n = static_cast<int>(std::lround(T / kDt));
  ImuPreintegration pre(noise_free(), ImuBias{});
  for (int k = 0; k < n; ++k) pre.integrate(Vector3d(0, s * s / r, 0), Vector3d(0, 0, w), kDt);
  // A constant twist is a circle; the held-sample integrator is exact for it.
  const double th = w * T;
  const Vector3d v_T(s * std::cos(th), s * std::sin(th), 0.0);
  const Vector3d p_T(r * std::sin(th), r * (1.0 - std::cos(th)), 0.0);
  EXPECT_NEAR((geometry::log_so3(pre.delta_R()) - Vector3d(0, 0, th)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((pre.delta_v() - (v_T - Vector3d(s, 0, 0))).norm(), 0.0, 1e-9);
  EXPECT_NEAR((pre.delta_p() - (p_T - Vector3d(s, 0, 0) * T)).norm(), 0.0, 1e-9);
}

TEST(ImuPreintegration, FastCircleWithThreeAxisTwistMatchesClosedForm) {
  // A general constant twist (w, a) in I: R(t) = Exp(w t), v(t) = v0 + int R a, p(t) likewise; the
  // closed form uses the same Jl and N integrals over the whole interval, so this checks the step
  // composition (many steps agree with one long step).
  const Vector3d w(0.3, -0.5, 1.1);
  const Vector3d a(0.2, 0.4, -0.1);
  const double T = 1.5;
  ImuPreintegration pre(noise_free(), ImuBias{});
  for (int k = 0; k < 300; ++k) pre.integrate(a, w, kDt);
  ImuPreintegration one(noise_free(), ImuBias{});
  one.integrate(a, w, T);
  EXPECT_NEAR(geometry::box_minus(pre.delta_R(), one.delta_R()).norm(), 0.0, 1e-9);
  EXPECT_NEAR((pre.delta_v() - one.delta_v()).norm(), 0.0, 1e-9);
  EXPECT_NEAR((pre.delta_p() - one.delta_p()).norm(), 0.0, 1e-9);
  // And the one-step result against direct quadrature of R(t) a (Simpson, 2000 intervals).
  Vector3d v = Vector3d::Zero();
  Vector3d p = Vector3d::Zero();
  const int m = 2000;
  const double h = T / m;
  auto f = [&](double t) { return Vector3d(geometry::exp_so3(w * t) * a); };
  auto g = [&](double t) { return Vector3d((T - t) * f(t)); };
  for (int i = 0; i < m; i += 2) {
    v += h / 3.0 * (f(i * h) + 4.0 * f((i + 1) * h) + f((i + 2) * h));
    p += h / 3.0 * (g(i * h) + 4.0 * g((i + 1) * h) + g((i + 2) * h));
  }
  EXPECT_NEAR((one.delta_v() - v).norm(), 0.0, 1e-9);
  EXPECT_NEAR((one.delta_p() - p).norm(), 0.0, 1e-9);
}

TEST(ImuPreintegration, BiasJacobiansMatchReintegrationToFirstOrder) {
  testing::Sampler sampler(7);
  const ImuBias bias_bar{Vector3d(0.05, -0.02, 0.03), Vector3d(0.004, -0.003, 0.002)};
  ImuPreintegration pre(noise_free(), bias_bar);
  for (int k = 0; k < 100; ++k) {
    pre.integrate(Vector3d(0.3, -0.1, 9.81) + sampler.vector3(0.5),
                  Vector3d(0.1, 0.2, -0.3) + sampler.vector3(0.2), kDt);
  }
  for (int trial = 0; trial < 5; ++trial) {
    const Vector3d dba = sampler.vector3(1e-3);
    const Vector3d dbg = sampler.vector3(1e-4);
    const ImuBias bias{bias_bar.accel + dba, bias_bar.gyro + dbg};
    ImuPreintegration re = pre;
    re.reintegrate(bias);
    // First order: the error is quadratic in the bias change, so it is small against the change itself.
    const double eps = dba.norm() + dbg.norm();
    EXPECT_LT(geometry::box_minus(pre.corrected_delta_R(bias), re.delta_R()).norm(), 1e-3 * eps);
    EXPECT_LT((pre.corrected_delta_v(bias) - re.delta_v()).norm(), 1e-3 * eps);
    EXPECT_LT((pre.corrected_delta_p(bias) - re.delta_p()).norm(), 1e-3 * eps);
    // And the correction itself is significant (the test could fail without the Jacobians).
    EXPECT_GT((pre.delta_v() - re.delta_v()).norm(), 1e-2 * eps);
  }
}

// The reference the structured propagation (3 x 3 blocks) must equal: one dense step of the header's
// formulas, Sigma <- F Sigma F^T + G Q G^T with the full 15 x 15 F and 15 x 15 G Q G^T, and the bias
// Jacobians' recursions as written in Forster Appendix B, all from the increments before the step.
struct DenseReference {
  Matrix15 P = Matrix15::Zero();
  Matrix3d dR_dbg = Matrix3d::Zero();
  Matrix3d dv_dba = Matrix3d::Zero();
  Matrix3d dv_dbg = Matrix3d::Zero();
  Matrix3d dp_dba = Matrix3d::Zero();
  Matrix3d dp_dbg = Matrix3d::Zero();

  void step(const ImuNoiseParams& noise, const ImuBias& bias_bar, const Matrix3d& dR, const Vector3d& acc,
            const Vector3d& gyr, double dt) {
    using geometry::hat;
    const double dt2 = dt * dt;
    const Vector3d a = acc - bias_bar.accel;
    const Vector3d phi = (gyr - bias_bar.gyro) * dt;
    const Matrix3d dR_step = geometry::exp_so3(phi);
    const Matrix3d Jr = geometry::right_jacobian_so3(phi);
    const Matrix3d H1 = geometry::left_jacobian_so3(phi);
    const Matrix3d H2 = double_integral_so3(phi);
    const Matrix3d dR_H1 = dR * H1;
    const Matrix3d dR_H2 = dR * H2;
    const Matrix3d dR_hat_a1 = dR * hat(H1 * a);
    const Matrix3d dR_hat_a2 = dR * hat(H2 * a);
    Matrix15 F = Matrix15::Identity();
    F.block<3, 3>(0, 0) = dR_step.transpose();
    F.block<3, 3>(3, 0) = -dR_hat_a1 * dt;
    F.block<3, 3>(6, 0) = -dR_hat_a2 * dt2;
    F.block<3, 3>(6, 3) = Matrix3d::Identity() * dt;
    F.block<3, 3>(0, 12) = -Jr * dt;
    F.block<3, 3>(3, 9) = -dR_H1 * dt;
    F.block<3, 3>(6, 9) = -dR_H2 * dt2;
    // G maps [gyro white, accel white, integration, accel walk, gyro walk] (15) into the error state.
    Eigen::Matrix<double, 15, 15> G = Eigen::Matrix<double, 15, 15>::Zero();
    G.block<3, 3>(0, 0) = Jr * dt;
    G.block<3, 3>(3, 3) = dR_H1 * dt;
    G.block<3, 3>(6, 3) = dR_H2 * dt2;
    G.block<3, 3>(6, 6) = Matrix3d::Identity();
    G.block<3, 3>(9, 9) = Matrix3d::Identity();
    G.block<3, 3>(12, 12) = Matrix3d::Identity();
    Eigen::Matrix<double, 15, 1> q;
    q << Vector3d::Constant(noise.gyro_noise_density * noise.gyro_noise_density / dt),
        Vector3d::Constant(noise.accel_noise_density * noise.accel_noise_density / dt),
        Vector3d::Constant(noise.integration_noise_density * noise.integration_noise_density * dt),
        Vector3d::Constant(noise.accel_bias_random_walk * noise.accel_bias_random_walk * dt),
        Vector3d::Constant(noise.gyro_bias_random_walk * noise.gyro_bias_random_walk * dt);
    P = (F * P * F.transpose() + G * q.asDiagonal() * G.transpose()).eval();
    const Matrix3d dR_hat_a = dR * hat(a);
    dp_dba += dv_dba * dt - dR_H2 * dt2;
    dp_dbg += dv_dbg * dt - dR_hat_a2 * dR_dbg * dt2 + dR_hat_a * (dt2 * dt2 / 6.0);
    dv_dba -= dR_H1 * dt;
    dv_dbg += -dR_hat_a1 * dR_dbg * dt + dR_hat_a * (0.5 * dt2);
    dR_dbg = (dR_step.transpose() * dR_dbg - Jr * dt).eval();
  }
};

double relative_difference(const Matrix3d& a, const Matrix3d& b) {
  return (a - b).norm() / std::max(b.norm(), 1e-300);
}

TEST(ImuPreintegration, StructuredCovarianceEqualsTheDenseFormula) {
  ImuNoiseParams noise;
  noise.gyro_bias_random_walk *= 100.0;  // bias blocks and their coupling well above rounding
  noise.accel_bias_random_walk *= 100.0;
  const ImuBias bias_bar{Vector3d(0.05, -0.02, 0.03), Vector3d(0.004, -0.003, 0.002)};
  testing::Sampler sampler(2024);
  ImuPreintegration pre(noise, bias_bar);
  DenseReference ref;
  // The increments by the header's recursion with so3.cpp's functions, in the same order.
  Matrix3d dR = Matrix3d::Identity();
  Vector3d dv = Vector3d::Zero();
  Vector3d dp = Vector3d::Zero();
  double worst_cov = 0.0;
  double worst_jac = 0.0;
  double worst_inc = 0.0;
  int large_steps = 0;
  for (int k = 0; k < 400; ++k) {
    const Vector3d acc = Vector3d(0.0, 0.0, 9.81) + sampler.vector3(2.0);
    // Every fifth rate is tiny (below so3.cpp's series threshold of 1e-4 rad a step), every seventh fast
    // (steps of 0.1 to 0.4 rad, across the step functions' series threshold of 0.2 rad), the others
    // ordinary: every branch of the step functions is compared.
    Vector3d rate = sampler.vector3(1.5);
    if (k % 5 == 0) rate = sampler.vector3(1e-3);
    double dt = sampler.uniform(0.001, 0.02);
    if (k % 7 == 3) {
      dt = 0.02;
      rate = sampler.unit_vector() * sampler.uniform(5.0, 20.0);
      ++large_steps;
    }
    const Vector3d gyr = bias_bar.gyro + rate;
    ref.step(noise, bias_bar, pre.delta_R(), acc, gyr, dt);
    pre.integrate(acc, gyr, dt);
    {
      const Vector3d a = acc - bias_bar.accel;
      const Vector3d phi = rate * dt;
      dp += dv * dt + dR * double_integral_so3(phi) * a * (dt * dt);
      dv += dR * geometry::left_jacobian_so3(phi) * a * dt;
      dR = (dR * geometry::exp_so3(phi)).eval();
      worst_inc =
          std::max({worst_inc, relative_difference(pre.delta_R(), dR),
                    (pre.delta_v() - dv).norm() / dv.norm(), (pre.delta_p() - dp).norm() / dp.norm()});
    }
    // Every entry against the dense one, in correlation units (entries span many orders of magnitude).
    const Matrix15& P = pre.covariance();
    for (int i = 0; i < 15; ++i) {
      for (int j = 0; j < 15; ++j) {
        const double scale = std::sqrt(ref.P(i, i) * ref.P(j, j));
        worst_cov = std::max(worst_cov, std::abs(P(i, j) - ref.P(i, j)) / scale);
      }
    }
    worst_jac = std::max(
        {worst_jac, relative_difference(pre.dR_dbg(), ref.dR_dbg),
         relative_difference(pre.dv_dba(), ref.dv_dba), relative_difference(pre.dv_dbg(), ref.dv_dbg),
         relative_difference(pre.dp_dba(), ref.dp_dba), relative_difference(pre.dp_dbg(), ref.dp_dbg)});
  }
  std::printf(
      "structured vs dense over 400 samples (%d fast): covariance %.2e (correlation units), bias Jacobians "
      "%.2e, increments %.2e (relative)\n",
      large_steps, worst_cov, worst_jac, worst_inc);
  EXPECT_LT(worst_cov, 1e-12);
  EXPECT_LT(worst_jac, 1e-12);
  EXPECT_LT(worst_inc, 1e-12);
  // The covariance is exactly symmetric.
  EXPECT_EQ((symmetry_gap(pre.covariance())), 0.0);
  // Re-integration with the same bias starts from the empty interval and repeats every step exactly.
  ImuPreintegration again = pre;
  again.reintegrate(bias_bar);
  EXPECT_EQ((again.covariance() - pre.covariance()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((again.dp_dbg() - pre.dp_dbg()).cwiseAbs().maxCoeff(), 0.0);
}

TEST(ImuPreintegration, DoubleIntegralMatchesQuadratureAcrossItsSeriesThreshold) {
  // N(phi) = int_0^1 (1 - s) Exp(s phi) ds by Simpson's rule (2000 intervals; its error is ~1e-16 here)
  // on both sides of the 0.2 rad where the coefficients switch from their Taylor series to the closed
  // form. A closed form at small angles is off by eps / t^2 (1e-10 at 1e-3 rad).
  const Vector3d axis = Vector3d(0.3, -0.5, 0.8).normalized();
  double worst = 0.0;
  for (const double t : {1e-7, 1e-4, 1e-3, 0.03, 0.1999999, 0.2000001, 0.5, 1.5}) {
    const Vector3d phi = axis * t;
    const int m = 2000;
    const double h = 1.0 / m;
    Matrix3d q = Matrix3d::Zero();
    for (int i = 0; i <= m; ++i) {
      const double w = (i == 0 || i == m) ? 1.0 : (i % 2 == 1 ? 4.0 : 2.0);
      q += (w * h / 3.0 * (1.0 - i * h)) * geometry::exp_so3(phi * (i * h));
    }
    const double err = (double_integral_so3(phi) - q).cwiseAbs().maxCoeff();
    worst = std::max(worst, err);
    EXPECT_LT(err, 1e-14) << "t = " << t;
  }
  std::printf("double_integral_so3 vs quadrature: worst %.2e absolute\n", worst);
}

TEST(ImuPreintegration, CovarianceMatchesMonteCarloWithin10Percent) {
  ImuNoiseParams noise;
  noise.integration_noise_density = 0.0;
  noise.gyro_bias_random_walk *= 100.0;  // make the bias blocks and their coupling visible in 0.5 s
  noise.accel_bias_random_walk *= 100.0;
  const int n = 100;
  std::vector<Vector3d> acc(n);
  std::vector<Vector3d> gyr(n);
  for (int k = 0; k < n; ++k) {
    const double t = k * kDt;
    acc[k] = Vector3d(0.5 * std::sin(3 * t), 0.3 * std::cos(2 * t), 9.81 + 0.2 * t);
    gyr[k] = Vector3d(0.4 * std::cos(t), -0.3, 0.6 * std::sin(2 * t));
  }
  ImuPreintegration nominal(noise, ImuBias{});
  for (int k = 0; k < n; ++k) nominal.integrate(acc[k], gyr[k], kDt);
  const Matrix15 P = nominal.covariance();

  testing::Sampler sampler(42);
  const int trials = 4000;
  Matrix15 S = Matrix15::Zero();
  const double sg = noise.gyro_noise_density / std::sqrt(kDt);
  const double sa = noise.accel_noise_density / std::sqrt(kDt);
  const double sbg = noise.gyro_bias_random_walk * std::sqrt(kDt);
  const double sba = noise.accel_bias_random_walk * std::sqrt(kDt);
  for (int trial = 0; trial < trials; ++trial) {
    // The true biases walk from zero; the measurements carry them plus white noise; integrating with the
    // nominal (zero) bias gives the error the covariance describes.
    ImuPreintegration noisy(noise, ImuBias{});
    Vector3d ba = Vector3d::Zero();
    Vector3d bg = Vector3d::Zero();
    for (int k = 0; k < n; ++k) {
      noisy.integrate(acc[k] + ba + sampler.vector3(sa), gyr[k] + bg + sampler.vector3(sg), kDt);
      ba += sampler.vector3(sba);
      bg += sampler.vector3(sbg);
    }
    Eigen::Matrix<double, 15, 1> e;
    // Errors as the header defines them: noisy minus noise-free, rotation on the right; the bias state is
    // the linearization bias minus the true one.
    e << geometry::box_minus(noisy.delta_R(), nominal.delta_R()), noisy.delta_v() - nominal.delta_v(),
        noisy.delta_p() - nominal.delta_p(), -ba, -bg;
    S += e * e.transpose();
  }
  S /= trials;
  // Compare the standard deviations of every coordinate (10 %) and the correlation structure.
  for (int i = 0; i < 15; ++i) {
    const double ratio = std::sqrt(S(i, i) / P(i, i));
    EXPECT_NEAR(ratio, 1.0, 0.1) << "coordinate " << i;
  }
  // Strong correlations (velocity-position, rotation-velocity) must match in value too.
  for (int i = 0; i < 15; ++i) {
    for (int j = 0; j < i; ++j) {
      const double rho_p = P(i, j) / std::sqrt(P(i, i) * P(j, j));
      const double rho_s = S(i, j) / std::sqrt(S(i, i) * S(j, j));
      if (std::abs(rho_p) > 0.3) {
        EXPECT_NEAR(rho_s, rho_p, 0.1) << i << "," << j;
      }
    }
  }
}

}  // namespace
}  // namespace plumbline::estimation
