// The Ceres manifolds checked with Ceres's own invariant matchers, plus their convention.
#include "core/geometry/ceres_manifolds.hpp"

#include <ceres/manifold_test_utils.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/geometry/so3.hpp"
#include "tests/support/random_samples.hpp"

namespace plumbline::geometry {
namespace {

using plumbline::testing::Sampler;

constexpr int kTrials = 1000;
constexpr double kTolerance = 1e-9;

Eigen::Vector4d coeffs(const Quaternion& q) { return q.coeffs(); }

TEST(SO3Manifold, SatisfiesTheManifoldInvariants) {
  const SO3Manifold manifold;
  Sampler s(21);
  for (int i = 0; i < kTrials; ++i) {
    const Eigen::Vector4d x = coeffs(exp_quaternion(s.rotation_vector_with_edge_cases(i)));
    // Ceres's matchers measure errors relative to |delta|, so a delta of 1e-9 would only measure
    // rounding; tiny angles are covered by x, and deltas reach up to pi - 1e-3.
    const Eigen::Vector3d delta = (i % 3 == 0) ? Eigen::Vector3d(s.unit_vector() * (M_PI - 1e-3))
                                               : s.rotation_vector(M_PI - 1e-3);
    // y = Plus(x, d) with |d| < pi keeps Plus(x, Minus(y, x)) on the same sign of the quaternion.
    Eigen::Vector4d y;
    manifold.Plus(x.data(), s.rotation_vector(M_PI - 1e-3).data(), y.data());
    using namespace ceres;  // the invariant macro names Ceres's matchers unqualified
    EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, x, delta, y, kTolerance);
  }
}

TEST(SO3Manifold, PerturbsOnTheRightWithAFullAngleTangent) {
  const SO3Manifold manifold;
  Sampler s(22);
  for (int i = 0; i < 100; ++i) {
    const Vector3 phi = s.rotation_vector();
    const Vector3 d = s.rotation_vector(1.0);
    const Eigen::Vector4d x = coeffs(exp_quaternion(phi));
    Eigen::Vector4d out;
    manifold.Plus(x.data(), d.data(), out.data());
    const Matrix3 R = Eigen::Map<const Quaternion>(out.data()).toRotationMatrix();
    EXPECT_LT((R - exp_so3(phi) * exp_so3(d)).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(SO3Manifold, DiffersFromCeresQuaternionManifold) {
  // Guard against mixing conventions: Ceres's EigenQuaternionManifold perturbs on the left.
  const SO3Manifold ours;
  const ceres::EigenQuaternionManifold stock;
  const Eigen::Vector4d x = coeffs(exp_quaternion(Vector3(0.3, -0.2, 1.1)));
  const Eigen::Vector3d d(0.1, 0.0, 0.0);
  Eigen::Vector4d a, b;
  ours.Plus(x.data(), d.data(), a.data());
  stock.Plus(x.data(), d.data(), b.data());
  EXPECT_GT((a - b).norm(), 1e-3);
}

TEST(PoseManifold, SatisfiesTheManifoldInvariants) {
  const PoseManifold manifold;
  const SO3Manifold rotation;
  Sampler s(23);
  for (int i = 0; i < kTrials; ++i) {
    Eigen::Matrix<double, 7, 1> x;
    x << coeffs(exp_quaternion(s.rotation_vector_with_edge_cases(i))), s.vector3(3.0);
    Eigen::Matrix<double, 6, 1> delta;
    delta << ((i % 3 == 0) ? Eigen::Vector3d(s.unit_vector() * (M_PI - 1e-3)) : s.rotation_vector(M_PI - 1e-3)),
        s.vector3(1.0);
    Eigen::Matrix<double, 6, 1> step;
    step << s.rotation_vector(M_PI - 1e-3), s.vector3(1.0);
    Eigen::Matrix<double, 7, 1> y;
    manifold.Plus(x.data(), step.data(), y.data());
    using namespace ceres;  // the invariant macro names Ceres's matchers unqualified
    EXPECT_THAT_MANIFOLD_INVARIANTS_HOLD(manifold, x, delta, y, kTolerance);
  }
}

TEST(PoseManifold, UpdatesPositionInTheParentFrame) {
  const PoseManifold manifold;
  Eigen::Matrix<double, 7, 1> x;
  x << coeffs(exp_quaternion(Vector3(0.0, 0.0, M_PI / 2))), 1.0, 2.0, 3.0;
  Eigen::Matrix<double, 6, 1> d;
  d << 0.0, 0.0, 0.0, 0.5, 0.0, 0.0;
  Eigen::Matrix<double, 7, 1> out;
  manifold.Plus(x.data(), d.data(), out.data());
  EXPECT_DOUBLE_EQ(out[4], 1.5);
  EXPECT_DOUBLE_EQ(out[5], 2.0);
  EXPECT_DOUBLE_EQ(out[6], 3.0);
}

}  // namespace
}  // namespace plumbline::geometry
