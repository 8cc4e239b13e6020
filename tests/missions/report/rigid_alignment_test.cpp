#include "missions/report/rigid_alignment.hpp"

#include <gtest/gtest.h>

#include <random>

#include <Eigen/Geometry>

namespace plumbline::missions {
namespace {

TEST(RigidAlignment, RecoversAKnownMotionExactly) {
  std::mt19937 rng(41);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const double angle = u(rng) * M_PI;
    const Eigen::Matrix2d R = Eigen::Rotation2Dd(angle).toRotationMatrix();
    const Eigen::Vector2d t(u(rng) * 5, u(rng) * 5);
    std::vector<Eigen::Vector2d> design, measured;
    for (int i = 0; i < 4; ++i) {
      design.emplace_back(u(rng), u(rng));
      measured.push_back(R.transpose() * (design.back() - t));  // measured = inverse motion of design
    }
    const auto a = align_rigid_2d(measured, design);
    ASSERT_TRUE(a);
    EXPECT_LT(a->max_residual, 1e-12);
    EXPECT_LT((a->R - R).norm(), 1e-12);
  }
}

TEST(RigidAlignment, TheSquareOfThePaperByHand) {
  // A 100 mm square marked with one corner 2 mm off along x: after the best rigid fit the error spreads
  // over the corners; the residuals are smaller than the raw 2 mm and their mean is 0.75 mm by symmetry.
  const std::vector<Eigen::Vector2d> design = {{0, 0}, {0.1, 0}, {0.1, 0.1}, {0, 0.1}};
  std::vector<Eigen::Vector2d> marked = design;
  marked[1].x() += 0.002;
  const auto a = align_rigid_2d(marked, design);
  ASSERT_TRUE(a);
  EXPECT_LT(a->max_residual, 0.002);
  EXPECT_GT(a->max_residual, 0.001);
  EXPECT_NEAR(a->mean_residual, 0.00075, 0.00015);
}

TEST(RigidAlignment, DegenerateInputsAreRefused) {
  EXPECT_FALSE(align_rigid_2d({{0, 0}}, {{0, 0}}));
  EXPECT_FALSE(align_rigid_2d({{1, 1}, {1, 1}}, {{0, 0}, {1, 0}}));
  EXPECT_FALSE(align_rigid_2d({{0, 0}, {1, 0}}, {{0, 0}}));
}

}  // namespace
}  // namespace plumbline::missions
