// Preintegration against closed-form motion, its bias Jacobians against re-integration, and its
// covariance against a Monte Carlo estimate.
#include "core/estimation/imu_preintegration.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "core/geometry/so3.hpp"
#include "tests/support/random_samples.hpp"

namespace plumbline::estimation {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kDt = 0.005;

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
    pre.integrate(Vector3d(0.3, -0.1, 9.81) + sampler.vector3(0.5), Vector3d(0.1, 0.2, -0.3) + sampler.vector3(0.2),
                  kDt);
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
