// Properties of SO(3) over seeded samples, with angles within 1e-8 of zero and of pi.
#include "core/geometry/so3.hpp"

#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include "tests/support/numerical_derivative.hpp"
#include "tests/support/random_samples.hpp"

namespace plumbline::geometry {
namespace {

using plumbline::testing::numerical_jacobian;
using plumbline::testing::Sampler;

constexpr int kTrials = 1000;

double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

TEST(SO3, HatIsTheCrossProductAndVeeItsInverse) {
  Sampler s(1);
  for (int i = 0; i < kTrials; ++i) {
    const Vector3 a = s.vector3(2.0);
    const Vector3 b = s.vector3(2.0);
    EXPECT_LT(max_abs(hat(a) * b - a.cross(b)), 1e-14);
    EXPECT_LT(max_abs(vee(hat(a)) - a), 1e-15);
    EXPECT_EQ(max_abs(hat(a) + hat(a).transpose()), 0.0);
  }
}

TEST(SO3, ExpMatchesTheMatrixExponentialAndIsARotation) {
  Sampler s(2);
  for (int i = 0; i < kTrials; ++i) {
    const Vector3 phi = s.rotation_vector_with_edge_cases(i);
    const Matrix3 R = exp_so3(phi);
    const Matrix3 W = hat(phi);
    const Matrix3 reference = W.exp();
    EXPECT_LT(max_abs(R - reference), 1e-13) << "phi = " << phi.transpose();
    EXPECT_LT(max_abs(R.transpose() * R - Matrix3::Identity()), 1e-14);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
    EXPECT_LT(max_abs(exp_quaternion(phi).toRotationMatrix() - R), 1e-14);
  }
}

TEST(SO3, ExpOfLogIsIdentityOnTheGroup) {
  Sampler s(3);
  for (int i = 0; i < kTrials; ++i) {
    const Matrix3 R = exp_so3(s.rotation_vector_with_edge_cases(i));
    EXPECT_LT(max_abs(exp_so3(log_so3(R)) - R), 1e-14) << "trial " << i;
  }
}

TEST(SO3, LogOfExpIsIdentityInsideTheBall) {
  Sampler s(4);
  for (int i = 0; i < kTrials; ++i) {
    const Vector3 phi = s.rotation_vector_with_edge_cases(i);
    // Near pi, a rotation by pi - eps about a is also one by pi + eps about -a: the angle is
    // conditioned as 1/eps there in the matrix, so allow more there than near zero.
    const double tolerance = (i % 4 == 1) ? 1e-7 : 1e-13;
    EXPECT_LT(max_abs(log_so3(exp_so3(phi)) - phi), tolerance) << "phi = " << phi.transpose();
    EXPECT_LT(max_abs(log_quaternion(exp_quaternion(phi)) - phi), 1e-13) << "phi = " << phi.transpose();
  }
}

TEST(SO3, LogOfAHalfTurnHasAngleExactlyPi) {
  for (const Vector3& axis : {Vector3(Vector3::UnitX()), Vector3(Vector3::UnitY()), Vector3(Vector3(1, 1, 1).normalized())}) {
    const Matrix3 R = Eigen::AngleAxisd(M_PI, axis).toRotationMatrix();
    const Vector3 phi = log_so3(R);
    EXPECT_NEAR(phi.norm(), M_PI, 1e-12);
    EXPECT_LT(max_abs(exp_so3(phi) - R), 1e-14);
  }
}

TEST(SO3, LogOfAnIdentityPlusTinyRotationKeepsItsDigits) {
  const Vector3 phi(3e-12, -1e-12, 2e-12);
  EXPECT_LT(max_abs(log_so3(exp_so3(phi)) - phi), 1e-24);
  EXPECT_EQ(log_so3(Matrix3::Identity()), Vector3::Zero());
}

TEST(SO3, CoefficientsAreContinuousAcrossTheSeriesThreshold) {
  const Vector3 axis = Vector3(0.3, -0.5, 0.8).normalized();
  for (const double theta : {1e-4, 1e-5}) {
    const Vector3 below = axis * theta * (1.0 - 1e-9);
    const Vector3 above = axis * theta * (1.0 + 1e-9);
    EXPECT_LT(max_abs(right_jacobian_so3(below) - right_jacobian_so3(above)), 1e-12);
    EXPECT_LT(max_abs(right_jacobian_inverse_so3(below) - right_jacobian_inverse_so3(above)), 1e-12);
    EXPECT_LT(max_abs(exp_so3(below) - exp_so3(above)), 1e-12);
  }
}

TEST(SO3, BoxMinusUndoesBoxPlus) {
  Sampler s(5);
  for (int i = 0; i < kTrials; ++i) {
    const Matrix3 R = exp_so3(s.rotation_vector());
    const Vector3 d = s.rotation_vector_with_edge_cases(i, M_PI - 1e-6);
    EXPECT_LT(max_abs(box_minus(box_plus(R, d), R) - d), 1e-9) << "d = " << d.transpose();
    EXPECT_EQ(max_abs(box_plus(R, Vector3::Zero()) - R), 0.0);
  }
}

TEST(SO3, RightJacobianMatchesNumericalDerivativeOfExp) {
  // Exp(phi)^T Exp(phi + d) ~= Exp(Jr(phi) d): differentiate Log(Exp(phi)^T Exp(phi + d)) at d = 0.
  Sampler s(6);
  for (int i = 0; i < kTrials; ++i) {
    const Vector3 phi = s.rotation_vector_with_edge_cases(i, M_PI - 1e-4);
    const Matrix3 R0t = exp_so3(phi).transpose();
    const auto f = [&](const Vector3& d) -> Vector3 { return log_so3(R0t * exp_so3(phi + d)); };
    const Matrix3 numerical = numerical_jacobian<3, 3>(f, Vector3::Zero().eval());
    EXPECT_LT(max_abs(right_jacobian_so3(phi) - numerical), 1e-8) << "phi = " << phi.transpose();
  }
}

TEST(SO3, LeftJacobianMatchesNumericalDerivativeOfExp) {
  Sampler s(7);
  for (int i = 0; i < kTrials; ++i) {
    const Vector3 phi = s.rotation_vector_with_edge_cases(i, M_PI - 1e-4);
    const Matrix3 R0t = exp_so3(phi).transpose();
    const auto f = [&](const Vector3& d) -> Vector3 { return log_so3(exp_so3(phi + d) * R0t); };
    const Matrix3 numerical = numerical_jacobian<3, 3>(f, Vector3::Zero().eval());
    EXPECT_LT(max_abs(left_jacobian_so3(phi) - numerical), 1e-8) << "phi = " << phi.transpose();
  }
}

TEST(SO3, InverseJacobiansMatchNumericalDerivativeOfLog) {
  // Log(Exp(phi) Exp(d)) ~= phi + Jr^-1(phi) d and Log(Exp(d) Exp(phi)) ~= phi + Jl^-1(phi) d.
  Sampler s(8);
  for (int i = 0; i < kTrials; ++i) {
    const Vector3 phi = s.rotation_vector_with_edge_cases(i, M_PI - 1e-4);
    const Matrix3 R = exp_so3(phi);
    const auto fr = [&](const Vector3& d) -> Vector3 { return log_so3(R * exp_so3(d)); };
    const auto fl = [&](const Vector3& d) -> Vector3 { return log_so3(exp_so3(d) * R); };
    // Near pi the inverse Jacobians grow like 1/(pi - theta): compare relative to their size.
    const Matrix3 Jri = right_jacobian_inverse_so3(phi);
    const Matrix3 Jli = left_jacobian_inverse_so3(phi);
    const double scale = std::max(1.0, max_abs(Jri));
    EXPECT_LT(max_abs(Jri - numerical_jacobian<3, 3>(fr, Vector3::Zero().eval())) / scale, 1e-6);
    EXPECT_LT(max_abs(Jli - numerical_jacobian<3, 3>(fl, Vector3::Zero().eval())) / scale, 1e-6);
  }
}

TEST(SO3, JacobianIdentitiesHold) {
  Sampler s(9);
  for (int i = 0; i < kTrials; ++i) {
    const Vector3 phi = s.rotation_vector_with_edge_cases(i);
    const Matrix3 Jr = right_jacobian_so3(phi);
    const Matrix3 Jl = left_jacobian_so3(phi);
    EXPECT_LT(max_abs(right_jacobian_inverse_so3(phi) * Jr - Matrix3::Identity()), 1e-12);
    EXPECT_LT(max_abs(left_jacobian_inverse_so3(phi) * Jl - Matrix3::Identity()), 1e-12);
    EXPECT_LT(max_abs(Jl - exp_so3(phi) * Jr), 1e-14);  // Jl = R Jr
    EXPECT_LT(max_abs(Jr * phi - phi), 1e-14);         // the axis is a fixed point
  }
}

TEST(SO3, NormalizeRotationReturnsTheClosestRotation) {
  Sampler s(10);
  for (int i = 0; i < 100; ++i) {
    const Matrix3 R = exp_so3(s.rotation_vector());
    Matrix3 noisy = R;
    for (int k = 0; k < 9; ++k) noisy(k / 3, k % 3) += s.normal(1e-6);
    const Matrix3 fixed = normalize_rotation(noisy);
    EXPECT_LT(max_abs(fixed.transpose() * fixed - Matrix3::Identity()), 1e-14);
    EXPECT_LT(max_abs(fixed - R), 1e-5);
  }
}

}  // namespace
}  // namespace plumbline::geometry
