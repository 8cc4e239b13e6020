// Properties of SE(3) over seeded samples, with rotation angles within 1e-8 of zero and of pi.
#include "core/geometry/se3.hpp"

#include <gtest/gtest.h>

#include <unsupported/Eigen/MatrixFunctions>

#include "core/geometry/so3.hpp"
#include "tests/support/numerical_derivative.hpp"
#include "tests/support/random_samples.hpp"

namespace plumbline::geometry {
namespace {

using plumbline::testing::numerical_jacobian;
using plumbline::testing::Sampler;

constexpr int kTrials = 1000;

double max_abs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

Vector6 twist(Sampler& s, int i, double max_angle = M_PI) {
  Vector6 xi;
  xi << s.rotation_vector_with_edge_cases(i, max_angle), s.vector3(1.0);
  return xi;
}

TEST(SE3, HatAndVeeAreInverse) {
  Sampler s(11);
  for (int i = 0; i < kTrials; ++i) {
    const Vector6 xi = twist(s, i);
    EXPECT_EQ(vee_se3(hat_se3(xi)), xi);
  }
}

TEST(SE3, ExpMatchesTheMatrixExponential) {
  Sampler s(12);
  for (int i = 0; i < kTrials; ++i) {
    const Vector6 xi = twist(s, i);
    const Eigen::Matrix4d reference = hat_se3(xi).exp();
    EXPECT_LT(max_abs(exp_se3(xi).matrix() - reference), 1e-12) << "xi = " << xi.transpose();
  }
}

TEST(SE3, ExpOfLogIsIdentityOnTheGroup) {
  Sampler s(13);
  for (int i = 0; i < kTrials; ++i) {
    const RigidTransform X = exp_se3(twist(s, i));
    EXPECT_TRUE(exp_se3(log_se3(X)).is_nearly_equal_to(X, 1e-13)) << "trial " << i;
  }
}

TEST(SE3, LogOfExpIsIdentityInsideTheBall) {
  Sampler s(14);
  for (int i = 0; i < kTrials; ++i) {
    const Vector6 xi = twist(s, i, M_PI - 1e-6);
    EXPECT_LT(max_abs(log_se3(exp_se3(xi)) - xi), 1e-8) << "xi = " << xi.transpose();
  }
}

TEST(SE3, BoxMinusUndoesBoxPlusAndZeroIsIdentity) {
  Sampler s(15);
  for (int i = 0; i < kTrials; ++i) {
    const RigidTransform X = exp_se3(twist(s, i + 2));
    const Vector6 d = twist(s, i, M_PI - 1e-6);
    EXPECT_LT(max_abs(box_minus(box_plus(X, d), X) - d), 1e-8);
    EXPECT_TRUE(box_plus(X, Vector6::Zero()).is_nearly_equal_to(X, 0.0));
  }
}

TEST(SE3, AdjointConjugatesTwists) {
  Sampler s(16);
  for (int i = 0; i < kTrials; ++i) {
    const RigidTransform X = exp_se3(twist(s, i + 2));
    const Vector6 xi = twist(s, i, 1.0);
    const RigidTransform lhs = X * exp_se3(xi) * X.inverse();
    EXPECT_TRUE(lhs.is_nearly_equal_to(exp_se3(adjoint_se3(X) * xi), 1e-12));
  }
}

TEST(SE3, RightAndLeftJacobiansMatchNumericalDerivativesOfExp) {
  Sampler s(17);
  for (int i = 0; i < kTrials; ++i) {
    const Vector6 xi = twist(s, i, M_PI - 1e-4);
    const RigidTransform X = exp_se3(xi);
    const RigidTransform Xi = X.inverse();
    const auto fr = [&](const Vector6& d) -> Vector6 { return log_se3(Xi * exp_se3(xi + d)); };
    const auto fl = [&](const Vector6& d) -> Vector6 { return log_se3(exp_se3(xi + d) * Xi); };
    EXPECT_LT(max_abs(right_jacobian_se3(xi) - numerical_jacobian<6, 6>(fr, Vector6::Zero().eval())), 1e-7)
        << "xi = " << xi.transpose();
    EXPECT_LT(max_abs(left_jacobian_se3(xi) - numerical_jacobian<6, 6>(fl, Vector6::Zero().eval())), 1e-7)
        << "xi = " << xi.transpose();
  }
}

TEST(SE3, InverseJacobiansMatchNumericalDerivativesOfLog) {
  Sampler s(18);
  for (int i = 0; i < kTrials; ++i) {
    const Vector6 xi = twist(s, i, M_PI - 1e-4);
    const RigidTransform X = exp_se3(xi);
    const auto fr = [&](const Vector6& d) -> Vector6 { return log_se3(X * exp_se3(d)); };
    const auto fl = [&](const Vector6& d) -> Vector6 { return log_se3(exp_se3(d) * X); };
    const Matrix6 Jri = right_jacobian_inverse_se3(xi);
    const Matrix6 Jli = left_jacobian_inverse_se3(xi);
    const double scale = std::max(1.0, std::max(max_abs(Jri), max_abs(Jli)));
    EXPECT_LT(max_abs(Jri - numerical_jacobian<6, 6>(fr, Vector6::Zero().eval())) / scale, 1e-6);
    EXPECT_LT(max_abs(Jli - numerical_jacobian<6, 6>(fl, Vector6::Zero().eval())) / scale, 1e-6);
  }
}

TEST(SE3, JacobianIdentitiesHold) {
  Sampler s(19);
  for (int i = 0; i < kTrials; ++i) {
    const Vector6 xi = twist(s, i);
    EXPECT_LT(max_abs(right_jacobian_inverse_se3(xi) * right_jacobian_se3(xi) - Matrix6::Identity()), 1e-10);
    EXPECT_LT(max_abs(left_jacobian_inverse_se3(xi) * left_jacobian_se3(xi) - Matrix6::Identity()), 1e-10);
    // Jl = Ad_Exp(xi) Jr.
    EXPECT_LT(max_abs(left_jacobian_se3(xi) - adjoint_se3(exp_se3(xi)) * right_jacobian_se3(xi)), 1e-10);
  }
}

}  // namespace
}  // namespace plumbline::geometry
