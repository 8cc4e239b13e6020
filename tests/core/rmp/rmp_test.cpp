// The RMP operators: pull-back, metric-weighted sum, natural-form resolution against the paper's literal
// form, and the guard of a (near-)zero summed metric.
#include "core/rmp/rmp.hpp"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <vector>

#include "core/geometry/so3.hpp"
#include "core/rmp/literal_rmp.hpp"
#include "tests/support/random_samples.hpp"

namespace plumbline::rmp {
namespace {

using Mat6 = Matrix<6>;
using Vec6 = Vector<6>;

Mat6 random_orthogonal(testing::Sampler& s) {
  Mat6 M;
  for (int i = 0; i < 36; ++i) M(i / 6, i % 6) = s.normal();
  return Eigen::HouseholderQR<Mat6>(M).householderQ();
}

Mat6 random_spd(testing::Sampler& s) {
  Mat6 B;
  for (int i = 0; i < 36; ++i) B(i / 6, i % 6) = s.normal();
  return B * B.transpose() + 0.1 * Mat6::Identity();
}

Vec6 random_vector(testing::Sampler& s, double scale = 1.0) {
  Vec6 v;
  for (int i = 0; i < 6; ++i) v(i) = s.normal(scale);
  return v;
}

TEST(RmpPullBack, OrthogonalJacobianAndFullRankMetricGiveTransposedForceAndCongruentMetric) {
  testing::Sampler s(11);
  for (int trial = 0; trial < 100; ++trial) {
    const Mat6 J = random_orthogonal(s);
    const Rmp<6> task{random_vector(s), random_spd(s)};
    const Rmp<6> pulled = pull_back<6, 6>(task, J);
    EXPECT_LT((pulled.f - J.transpose() * task.f).norm(), 1e-10 * task.f.norm());
    EXPECT_LT((pulled.A - J.transpose() * task.A * J).norm(), 1e-12 * task.A.norm());
    const Rmp<6> literal = literal::pull_back<6, 6>(task, J);
    EXPECT_LT((literal.f - pulled.f).norm(), 1e-10 * task.f.norm());
  }
}

TEST(RmpSum, ASumOfOnePolicyIsThatPolicy) {
  testing::Sampler s(12);
  const Rmp<6> policy{random_vector(s), random_spd(s)};
  RmpAccumulator<6> acc;
  acc.add(policy);
  const Resolution<6> r = acc.resolve();
  EXPECT_FALSE(r.degenerate);
  EXPECT_EQ(r.rank, 6);
  EXPECT_LT((r.accel - policy.f).norm(), 1e-12 * policy.f.norm());
  EXPECT_EQ(r.metric, policy.A);

  // Rank-deficient: a policy on x and y only yields exactly its x, y and nothing elsewhere.
  DiagonalRmp<6> planar;
  planar.f << 0.3, -0.2, 5.0, 5.0, 5.0, 5.0;
  planar.metric << 2.0, 2.0, 0.0, 0.0, 0.0, 0.0;
  RmpAccumulator<6> acc2;
  acc2.add<6>(planar, Mat6::Identity());
  const Resolution<6> r2 = acc2.resolve();
  EXPECT_EQ(r2.rank, 2);
  EXPECT_NEAR(r2.accel(0), 0.3, 1e-15);
  EXPECT_NEAR(r2.accel(1), -0.2, 1e-15);
  EXPECT_EQ(r2.accel.tail<4>().norm(), 0.0);
}

TEST(RmpSum, OneWeightedAxisThroughARotationResolvesAlongItsRow) {
  testing::Sampler s(14);
  for (int trial = 0; trial < 100; ++trial) {
    const Eigen::Matrix3d R = geometry::exp_so3(s.rotation_vector());
    DiagonalRmp<3> yaw;
    yaw.f(2) = s.normal();
    yaw.metric(2) = s.uniform(0.1, 10.0);
    RmpAccumulator<3> acc;
    acc.add<3>(yaw, R);  // the closed-form single-axis case
    const Resolution<3> fast = acc.resolve();
    const Resolution<3> general = resolve<3>(acc.weighted_force(), acc.metric());
    EXPECT_EQ(fast.rank, 1);
    EXPECT_LT((fast.accel - general.accel).norm(), 1e-12 * (1.0 + general.accel.norm()));
    EXPECT_LT((fast.accel - R.row(2).transpose() * yaw.f(2)).norm(), 1e-14);
  }
}

TEST(RmpSum, TwoAttractorsOnOneAxisResolveToTheirWeightedMean) {
  const double w1 = 0.7;
  const double w2 = 2.9;
  const double f1 = 1.5;
  const double f2 = -0.4;
  DiagonalRmp<6> a;
  DiagonalRmp<6> b;
  a.f(2) = f1;
  a.metric(2) = w1;
  b.f(2) = f2;
  b.metric(2) = w2;
  RmpAccumulator<6> acc;
  acc.add<6>(a, Mat6::Identity());
  acc.add<6>(b, Mat6::Identity());
  const Resolution<6> r = acc.resolve();
  EXPECT_NEAR(r.accel(2), (w1 * f1 + w2 * f2) / (w1 + w2), 1e-15);
  EXPECT_NEAR(r.metric(2, 2), w1 + w2, 1e-15);
  EXPECT_EQ(r.accel.norm(), std::abs(r.accel(2)));
}

TEST(RmpSum, AZeroOrDisabledMetricHasNoInfluence) {
  testing::Sampler s(13);
  const Rmp<6> policy{random_vector(s), random_spd(s)};
  RmpAccumulator<6> alone;
  alone.add(policy);

  RmpAccumulator<6> with_disabled = alone;
  Rmp<6> disabled{random_vector(s, 1e6), Mat6::Zero()};  // full metric scaled by zero
  with_disabled.add<6>(disabled, random_orthogonal(s));
  DiagonalRmp<6> disabled_diagonal;  // a diagonal one, even with a non-finite acceleration
  disabled_diagonal.f.setConstant(std::numeric_limits<double>::infinity());
  with_disabled.add<6>(disabled_diagonal, random_orthogonal(s));
  EXPECT_EQ(with_disabled.resolve().accel, alone.resolve().accel);
  EXPECT_EQ(with_disabled.metric(), alone.metric());
}

TEST(RmpSum, NearZeroTotalMetricGivesZeroAccelerationNotNaN) {
  RmpAccumulator<6> empty;
  const Resolution<6> r0 = empty.resolve();
  EXPECT_TRUE(r0.degenerate);
  EXPECT_EQ(r0.accel, Vec6::Zero());

  DiagonalRmp<6> faint;
  faint.f.setConstant(3.0);
  faint.metric.setConstant(1e-14);
  RmpAccumulator<6> acc;
  acc.add<6>(faint, Mat6::Identity());
  const Resolution<6> r = acc.resolve();
  EXPECT_TRUE(r.degenerate);
  EXPECT_TRUE(r.accel.allFinite());
  EXPECT_EQ(r.accel, Vec6::Zero());

  // Just above the guard the policy acts again, metric-independent as a single policy must be.
  faint.metric.setConstant(1e-9);
  RmpAccumulator<6> acc2;
  acc2.add<6>(faint, Mat6::Identity());
  EXPECT_FALSE(acc2.resolve().degenerate);
  EXPECT_LT((acc2.resolve().accel - faint.f).norm(), 1e-12);
}

// One random case: 1 to 5 policies on 6-D tasks; either the structure of the real policies (a rotation on
// both blocks, a diagonal metric with axes masked out) or a general well-conditioned Jacobian with a PSD
// metric of random rank. Many sums are rank-deficient, where the minimum-norm solution matters.
struct RandomCase {
  std::vector<Rmp<6>> tasks;
  std::vector<Mat6> jacobians;
};

RandomCase random_case(testing::Sampler& s) {
  RandomCase c;
  const int count = 1 + static_cast<int>(s.uniform(0.0, 5.0));
  const bool structured = s.uniform(0.0, 1.0) < 0.5;
  for (int i = 0; i < count; ++i) {
    Rmp<6> task;
    task.f = random_vector(s, std::pow(10.0, s.uniform(-2.0, 2.0)));
    Mat6 J = Mat6::Zero();
    if (structured) {
      const Eigen::Matrix3d R = geometry::exp_so3(s.rotation_vector());
      J.topLeftCorner<3, 3>() = R;
      J.bottomRightCorner<3, 3>() = R;
      Vec6 metric = Vec6::Zero();
      for (int k = 0; k < 6; ++k) metric(k) = s.uniform(0.0, 1.0) < 0.4 ? s.uniform(0.1, 10.0) : 0.0;
      task.A = metric.asDiagonal();
    } else {
      // General, but with singular values in [0.3, 3]: the literal form's per-policy pseudo-inverses lose
      // precision with the condition number of J^T A J, the natural form does not.
      Vec6 singular;
      for (int k = 0; k < 6; ++k) singular(k) = s.uniform(0.3, 3.0);
      J = random_orthogonal(s) * singular.asDiagonal() * random_orthogonal(s);
      // A PSD metric of random rank, its nonzero eigenvalues weights in [0.1, 10] like the policies'.
      const int rank = 1 + static_cast<int>(s.uniform(0.0, 6.0));
      Vec6 eigenvalues = Vec6::Zero();
      for (int k = 0; k < rank; ++k) eigenvalues(k) = s.uniform(0.1, 10.0);
      const Mat6 Q = random_orthogonal(s);
      task.A = Q * eigenvalues.asDiagonal() * Q.transpose();
      task.A = 0.5 * (task.A + task.A.transpose()).eval();
    }
    c.tasks.push_back(task);
    c.jacobians.push_back(J);
  }
  return c;
}

// Condition number of M on its range (eigenvalues above 1e-10 of the largest).
double range_condition(const Mat6& M) {
  const Vec6 lambda = Eigen::SelfAdjointEigenSolver<Mat6>(M).eigenvalues();
  const double largest = lambda.maxCoeff();
  double smallest = largest;
  for (int k = 0; k < 6; ++k) {
    if (lambda(k) > 1e-10 * largest) smallest = std::min(smallest, lambda(k));
  }
  return largest / smallest;
}

// 10,000 cases whose summed metric has a condition number on its range of at most 1e6: beyond that both
// forms are only as accurate as 1e-16 times the condition number and differ in rounding, not in math
// (those draws are redrawn, and counted).
TEST(RmpResolution, NaturalFormEqualsThePapersLiteralFormOn10000RandomCases) {
  testing::Sampler s(2026);
  int rank_deficient = 0;
  int redrawn = 0;
  double worst = 0.0;
  for (int trial = 0; trial < 10000; ++trial) {
    RandomCase c = random_case(s);
    RmpAccumulator<6> acc;
    for (;;) {
      acc.clear();
      for (std::size_t i = 0; i < c.tasks.size(); ++i) acc.add<6>(c.tasks[i], c.jacobians[i]);
      if (range_condition(acc.metric()) <= 1e6) break;
      ++redrawn;
      c = random_case(s);
    }
    std::vector<Rmp<6>> pulled;
    for (std::size_t i = 0; i < c.tasks.size(); ++i) {
      pulled.push_back(literal::pull_back<6, 6>(c.tasks[i], c.jacobians[i]));
    }
    const Rmp<6> literal = literal::sum<6>(pulled);
    const Resolution<6> natural = acc.resolve();
    if (literal.A.isZero(0.0)) {
      EXPECT_TRUE(natural.degenerate);
      EXPECT_EQ(natural.accel, Vec6::Zero());
      continue;
    }
    rank_deficient += natural.rank < 6 ? 1 : 0;
    const double error = (natural.accel - literal.f).norm() / literal.f.norm();
    worst = std::max(worst, error);
    ASSERT_LE(error, 1e-9) << "trial " << trial << ", rank " << natural.rank;
    ASSERT_LE((natural.metric - literal.A).norm(), 1e-12 * literal.A.norm()) << "trial " << trial;
  }
  EXPECT_GT(rank_deficient, 1000) << "the cases must exercise rank-deficient sums";
  EXPECT_LT(redrawn, 500) << "ill-conditioned draws must stay rare";
  RecordProperty("worst_relative_error", std::to_string(worst));
  RecordProperty("redrawn", std::to_string(redrawn));
  std::printf("natural vs literal: worst relative error %.3g over 10000 cases (%d rank-deficient, %d redrawn)\n",
              worst, rank_deficient, redrawn);
}

}  // namespace
}  // namespace plumbline::rmp

namespace plumbline::rmp {
namespace {

// The 3-D sums of the navigation cycle (base linear, base angular, end-effector) take the accumulator's
// fast paths: the closed-form pivoted LDL^T of a full-rank 3x3 metric, the diagonal solve of policies on
// the configuration's own axes (add_diagonal, add_axis), the single-axis closed form. 10,000 seeded cases
// built like the cycle's (1 to 5 diagonal-metric policies, each on the configuration axes or through a
// rotation, axes masked out at random), each equal to the paper's literal form to 1e-9 relative.
TEST(RmpResolution, TheThreeDimensionalFastPathsEqualThePapersLiteralForm) {
  using Mat3 = Matrix<3>;
  using Vec3 = Vector<3>;
  testing::Sampler s(2027);
  int full_rank = 0, full_rank_rotated = 0, diagonal_deficient = 0, rank_one = 0, redrawn = 0;
  double worst = 0.0;
  for (int trial = 0; trial < 10000; ++trial) {
    std::vector<Rmp<3>> pulled;
    RmpAccumulator<3> acc;
    bool all_on_axes = true;
    for (;;) {
      pulled.clear();
      acc.clear();
      all_on_axes = true;
      const int count = 1 + static_cast<int>(s.uniform(0.0, 5.0));
      for (int i = 0; i < count; ++i) {
        Vec3 f, metric;
        for (int k = 0; k < 3; ++k) {
          f(k) = s.normal(std::pow(10.0, s.uniform(-2.0, 2.0)));
          metric(k) = s.uniform(0.0, 1.0) < 0.5 ? s.uniform(0.1, 10.0) : 0.0;
        }
        const bool on_axes = s.uniform(0.0, 1.0) < 0.5;
        const Mat3 R = on_axes ? Mat3::Identity() : Mat3(geometry::exp_so3(s.rotation_vector()));
        if (on_axes) {
          acc.add_diagonal(f, metric);
        } else {
          acc.add<3>(DiagonalRmp<3>{f, metric}, R);
          all_on_axes = false;
        }
        pulled.push_back(literal::pull_back<3, 3>(Rmp<3>{f, metric.asDiagonal().toDenseMatrix()}, R));
      }
      const Eigen::Vector3d lambda = Eigen::SelfAdjointEigenSolver<Mat3>(acc.metric()).eigenvalues();
      double smallest = lambda.maxCoeff();
      for (int k = 0; k < 3; ++k) {
        if (lambda(k) > 1e-10 * lambda.maxCoeff()) smallest = std::min(smallest, lambda(k));
      }
      if (!(lambda.maxCoeff() > 0.0) || lambda.maxCoeff() / smallest <= 1e6) break;
      ++redrawn;
    }
    const Rmp<3> literal = literal::sum<3>(pulled);
    const Resolution<3> natural = acc.resolve();
    if (literal.A.isZero(0.0)) {
      EXPECT_TRUE(natural.degenerate);
      EXPECT_EQ(natural.accel, Vec3::Zero());
      continue;
    }
    if (natural.rank == 3) ++full_rank;
    if (natural.rank == 3 && !all_on_axes) ++full_rank_rotated;
    if (natural.rank < 3 && natural.rank > 1 && all_on_axes) ++diagonal_deficient;
    if (natural.rank == 1) ++rank_one;
    const double error = (natural.accel - literal.f).norm() / literal.f.norm();
    worst = std::max(worst, error);
    ASSERT_LE(error, 1e-9) << "trial " << trial << ", rank " << natural.rank;
    ASSERT_LE((natural.metric - literal.A).norm(), 1e-12 * literal.A.norm()) << "trial " << trial;
  }
  EXPECT_GT(full_rank_rotated, 1000) << "the closed-form full-rank path must be exercised";
  EXPECT_GT(diagonal_deficient, 500) << "the diagonal path must be exercised with axes left out";
  EXPECT_GT(rank_one, 500) << "the single-axis path must be exercised";
  EXPECT_LT(redrawn, 500);
  std::printf("3-D fast paths vs literal: worst relative error %.3g (%d full rank, %d of them rotated, %d diagonal "
              "rank-deficient, %d rank one, %d redrawn)\n",
              worst, full_rank, full_rank_rotated, diagonal_deficient, rank_one, redrawn);
}

}  // namespace
}  // namespace plumbline::rmp
