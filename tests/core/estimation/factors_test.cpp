// Every factor's analytic Jacobians against numerical ones, and each residual's zero at the truth.
#include <cmath>

#include <gtest/gtest.h>

#include "core/estimation/global_factors.hpp"
#include "core/estimation/local_factors.hpp"
#include "core/estimation/state_blocks.hpp"
#include "core/geometry/so3.hpp"
#include "tests/core/estimation/factor_check.hpp"
#include "tests/support/random_samples.hpp"

namespace plumbline::estimation {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using geometry::RigidTransform;

std::vector<double> pose_block(const RigidTransform& X) {
  std::vector<double> b(7);
  pose_to_block(X, b.data());
  return b;
}

std::vector<double> vec_block(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

RigidTransform random_pose(plumbline::testing::Sampler& s, double scale = 2.0) {
  return RigidTransform(geometry::exp_so3(s.rotation_vector(2.5)), s.vector3(scale));
}

constexpr double kTol = 1e-6;

TEST(ImuFactor, AnalyticJacobiansMatchNumerical) {
  plumbline::testing::Sampler s(3);
  for (int trial = 0; trial < 10; ++trial) {
    ImuNoiseParams noise;
    ImuPreintegration pre(noise, ImuBias{s.vector3(0.05), s.vector3(0.01)});
    const int n = 1 + trial * 7;
    for (int k = 0; k < n; ++k) pre.integrate(Vector3d(0, 0, 9.81) + s.vector3(1.0), s.vector3(0.5), 0.005);
    ImuFactor f(&pre, noise.gravity);
    Vector6 b;
    b << s.vector3(0.06), s.vector3(0.012);
    const double err = testing::max_jacobian_error(
        f, {pose_block(random_pose(s)), vec_block(s.vector3(1.0)), vec_block(b), pose_block(random_pose(s)),
            vec_block(s.vector3(1.0))});
    EXPECT_LT(err, kTol) << "trial " << trial;
  }
}

TEST(ImuFactor, ResidualVanishesAtTheTrueStates) {
  // Integrate a known motion with gravity, place the states at the truth: the residual is zero.
  ImuNoiseParams noise;
  const Vector3d w(0.1, -0.2, 0.3);
  const Vector3d a_world(0.2, 0.1, -0.3);  // true acceleration in O, constant
  const Vector3d g(0, 0, -noise.gravity);
  const double dt = 0.005;
  const int n = 100;
  RigidTransform X_i(geometry::exp_so3(Vector3d(0.1, 0.2, -0.4)), Vector3d(1, 2, 3));
  const Vector3d v_i(0.3, -0.1, 0.05);
  Matrix3d R = X_i.rotation();
  Vector3d p = X_i.translation();
  Vector3d v = v_i;
  ImuPreintegration pre(noise, ImuBias{});
  for (int k = 0; k < n; ++k) {
    // Specific force and rate held over each sample while the body turns; the truth follows it with
    // 200 Euler sub-steps (independent of the integrator's closed-form step).
    const Vector3d f_I = R.transpose() * (a_world - g);
    pre.integrate(f_I, w, dt);
    const int sub = 200;
    const double h = dt / sub;
    for (int j = 0; j < sub; ++j) {
      const Vector3d acc = R * f_I + g;
      p += v * h + 0.5 * acc * h * h;
      v += acc * h;
      R = R * geometry::exp_so3(w * h);
    }
  }
  ImuFactor f(&pre, noise.gravity);
  const auto pi = pose_block(X_i);
  const auto pj = pose_block(RigidTransform(R, p));
  const std::vector<double> bi(6, 0.0);
  const double* params[] = {pi.data(), v_i.data(), bi.data(), pj.data(), v.data()};
  Eigen::Matrix<double, 9, 1> r;
  f.Evaluate(params, r.data(), nullptr);
  // Whitened residual: below a tenth of a sigma.
  EXPECT_LT(r.norm(), 0.1);
}

TEST(BiasRandomWalkFactor, AnalyticJacobiansMatchNumerical) {
  plumbline::testing::Sampler s(4);
  BiasRandomWalkFactor f(ImuNoiseParams{}, 0.033);
  Vector6 a;
  Vector6 b;
  a << s.vector3(0.1), s.vector3(0.01);
  b << s.vector3(0.1), s.vector3(0.01);
  // The whitened residual scales by ~1e4; compare relative to that.
  EXPECT_LT(testing::max_jacobian_error(f, {vec_block(a), vec_block(b)}), kTol);
}

TEST(VioBetweenFactor, AnalyticJacobiansMatchNumericalAndVanishAtTruth) {
  plumbline::testing::Sampler s(5);
  for (int trial = 0; trial < 20; ++trial) {
    const RigidTransform X_IV = random_pose(s, 0.2);
    const RigidTransform X_1 = random_pose(s);
    const RigidTransform X_2 = random_pose(s);
    const RigidTransform Z = (X_1 * X_IV).inverse() * (X_2 * X_IV);
    VioBetweenFactor truth(Z, X_IV, 1e-3, 1e-3);
    const auto b1 = pose_block(X_1);
    const auto b2 = pose_block(X_2);
    const double* params[] = {b1.data(), b2.data()};
    Vector6 r;
    truth.Evaluate(params, r.data(), nullptr);
    EXPECT_LT(r.norm(), 1e-9);
    const RigidTransform Z_noisy = Z * RigidTransform(geometry::exp_so3(s.vector3(0.05)), s.vector3(0.05));
    VioBetweenFactor f(Z_noisy, X_IV, 1e-3, 2e-3);
    EXPECT_LT(testing::max_jacobian_error(f, {b1, b2}, 1e-7), kTol * 10) << trial;
  }
}

TEST(VioAbsoluteFactor, AnalyticJacobiansMatchNumericalAndVanishAtTruth) {
  plumbline::testing::Sampler s(9);
  for (int trial = 0; trial < 20; ++trial) {
    const RigidTransform X_IV = random_pose(s, 0.2);
    const RigidTransform X_OI = random_pose(s);
    VioAbsoluteFactor truth(X_OI * X_IV, X_IV, 1e-3, 1e-3);
    const auto b = pose_block(X_OI);
    const double* params[] = {b.data()};
    Eigen::Vector4d r;
    truth.Evaluate(params, r.data(), nullptr);
    EXPECT_LT(r.norm(), 1e-9);
    const RigidTransform noisy = X_OI * X_IV * RigidTransform(geometry::exp_so3(s.vector3(0.05)), s.vector3(0.05));
    VioAbsoluteFactor f(noisy, X_IV, 2e-3, 1e-3);
    EXPECT_LT(testing::max_jacobian_error(f, {b}, 1e-7), kTol * 10) << trial;
  }
}

TEST(VioAbsoluteFactor, SeesYawAndPositionButNotTilt) {
  const RigidTransform X_IV(geometry::rotation_z(0.3), Vector3d(0.05, 0.0, -0.02));
  const RigidTransform X_OI(geometry::exp_so3(Vector3d(0.1, -0.05, 0.7)), Vector3d(1.0, 2.0, 1.5));
  const RigidTransform X_OV = X_OI * X_IV;
  auto residual = [&](const RigidTransform& X_OI_estimate) {
    VioAbsoluteFactor f(X_OV, X_IV, 1e-3, 1e-3);
    const auto b = pose_block(X_OI_estimate);
    const double* params[] = {b.data()};
    Eigen::Vector4d r;
    f.Evaluate(params, r.data(), nullptr);
    return r;
  };
  // A tilt about the point V (rotating I about V's origin in O) leaves every residual at zero.
  const Matrix3d tilt = geometry::exp_so3(Vector3d(4e-3, -3e-3, 0.0));
  const Vector3d p_OV = X_OV.translation();
  const RigidTransform tilted(tilt * X_OI.rotation(), tilt * (X_OI.translation() - p_OV) + p_OV);
  EXPECT_LT(residual(tilted).norm(), 1e-9);
  // A yaw of 1 mrad about O's vertical is one sigma on the first residual.
  const Matrix3d yaw = geometry::rotation_z(1e-3);
  const RigidTransform yawed(yaw * X_OI.rotation(), yaw * (X_OI.translation() - p_OV) + p_OV);
  EXPECT_NEAR(std::abs(residual(yawed)[0]), 1.0, 1e-3);
  EXPECT_LT(residual(yawed).tail<3>().norm(), 1e-9);
  // 1 mm of position is one sigma per axis.
  const RigidTransform moved(X_OI.rotation(), X_OI.translation() + Vector3d(1e-3, 0.0, 0.0));
  EXPECT_NEAR(residual(moved)[1], 1.0, 1e-9);
}

TEST(PrismDisplacementFactor, AnalyticJacobiansMatchNumericalAndVanishAtTruth) {
  plumbline::testing::Sampler s(6);
  const Vector3d p_IP(0.0, 0.15, -0.12);
  for (int trial = 0; trial < 10; ++trial) {
    const RigidTransform X_1 = random_pose(s);
    const RigidTransform X_2 = random_pose(s);
    const Vector3d d = X_2 * p_IP - X_1 * p_IP;
    PrismDisplacementFactor truth(d, p_IP, 2e-3);
    const auto b1 = pose_block(X_1);
    const auto b2 = pose_block(X_2);
    const double* params[] = {b1.data(), b2.data()};
    Vector3d r;
    truth.Evaluate(params, r.data(), nullptr);
    EXPECT_LT(r.norm(), 1e-9);
    PrismDisplacementFactor f(d + s.vector3(0.01), p_IP, 2e-3);
    EXPECT_LT(testing::max_jacobian_error(f, {b1, b2}, 1e-7), kTol * 10);
  }
}

TEST(ReferenceFrameFactor, AnalyticJacobiansMatchNumericalAndVanishAtTruth) {
  plumbline::testing::Sampler s(7);
  for (int trial = 0; trial < 10; ++trial) {
    const RigidTransform X_BO = random_pose(s, 5.0);
    const Vector3d p_OP = s.vector3(3.0);
    ReferenceFrameFactor truth(X_BO * p_OP, p_OP, 3e-3);
    const auto b = pose_block(X_BO);
    const double* params[] = {b.data()};
    Vector3d r;
    truth.Evaluate(params, r.data(), nullptr);
    EXPECT_LT(r.norm(), 1e-9);
    ReferenceFrameFactor f(X_BO * p_OP + s.vector3(0.05), p_OP, 3e-3);
    EXPECT_LT(testing::max_jacobian_error(f, {b}, 1e-7), kTol * 10);
  }
}

TEST(IdentityBetweenFactor, AnalyticJacobiansMatchNumerical) {
  plumbline::testing::Sampler s(8);
  IdentityBetweenFactor f(1e-3, 1e-2);
  for (int trial = 0; trial < 10; ++trial) {
    const RigidTransform X_a = random_pose(s);
    const RigidTransform X_b = X_a * RigidTransform(geometry::exp_so3(s.vector3(0.3)), s.vector3(0.3));
    EXPECT_LT(testing::max_jacobian_error(f, {pose_block(X_a), pose_block(X_b)}, 1e-7), kTol * 10);
  }
}

}  // namespace
}  // namespace plumbline::estimation
