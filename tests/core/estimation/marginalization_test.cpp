// The marginalization prior against the exact Schur complement of the linearized system.
#include "core/estimation/marginalization.hpp"

#include <gtest/gtest.h>

#include <ceres/crs_matrix.h>
#include <ceres/loss_function.h>

#include "core/estimation/local_factors.hpp"
#include "core/estimation/state_blocks.hpp"
#include "core/geometry/ceres_manifolds.hpp"
#include "core/geometry/so3.hpp"
#include "tests/core/estimation/factor_check.hpp"
#include "tests/support/random_samples.hpp"

namespace plumbline::estimation {
namespace {

using geometry::RigidTransform;

TEST(Marginalization, PriorEqualsTheExactSchurComplement) {
  plumbline::testing::Sampler s(11);
  ImuNoiseParams noise;
  ceres::Problem::Options po;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  geometry::PoseManifold manifold;
  // Three nodes with poses, velocities, biases; IMU and bias factors between them, a VIO factor 0-2
  // (robust, so the loss's corrector is part of the linearization), a prior on node 0.
  double pose[3][7];
  double vel[3][3];
  double bias[3][6];
  for (int i = 0; i < 3; ++i) {
    pose_to_block(RigidTransform(geometry::exp_so3(s.vector3(0.3)), s.vector3(1.0)), pose[i]);
    for (int k = 0; k < 3; ++k) vel[i][k] = s.normal(0.3);
    for (int k = 0; k < 6; ++k) bias[i][k] = s.normal(0.01);
    problem.AddParameterBlock(pose[i], 7, &manifold);
  }
  std::vector<std::unique_ptr<ImuPreintegration>> pre;
  std::vector<ceres::ResidualBlockId> touching_0;
  for (int i = 0; i < 2; ++i) {
    pre.push_back(std::make_unique<ImuPreintegration>(noise, ImuBias{}));
    for (int k = 0; k < 20; ++k) pre.back()->integrate(Eigen::Vector3d(0, 0, 9.81) + s.vector3(0.3), s.vector3(0.2), 0.005);
    const auto imu = problem.AddResidualBlock(new ImuFactor(pre.back().get(), noise.gravity), nullptr, pose[i], vel[i],
                                              bias[i], pose[i + 1], vel[i + 1]);
    const auto rw = problem.AddResidualBlock(new BiasRandomWalkFactor(noise, 0.1), nullptr, bias[i], bias[i + 1]);
    if (i == 0) touching_0.insert(touching_0.end(), {imu, rw});
  }
  const RigidTransform X_IV(Eigen::Vector3d(0.1, 0.0, -0.05));
  const auto vio = problem.AddResidualBlock(
      new VioBetweenFactor(RigidTransform(geometry::exp_so3(s.vector3(0.1)), s.vector3(0.2)), X_IV, 1e-2, 1e-2),
      new ceres::HuberLoss(3.0), pose[0], pose[2]);
  touching_0.push_back(vio);
  Eigen::MatrixXd L = Eigen::MatrixXd::Identity(15, 15) * 10.0;
  auto first = LinearPrior::from_sqrt_information({pose[0], vel[0], bias[0]}, {7, 3, 6}, {6, 3, 6}, L);
  touching_0.push_back(problem.AddResidualBlock(first.release(), nullptr, pose[0], vel[0], bias[0]));

  const std::vector<double*> removed = {pose[0], vel[0], bias[0]};
  const std::unique_ptr<LinearPrior> prior = marginalize(problem, touching_0, removed);
  ASSERT_NE(prior, nullptr);

  // The exact linearization of the same factors by Ceres itself, columns ordered removed then kept as
  // the prior orders them.
  ceres::Problem::EvaluateOptions eo;
  eo.residual_blocks = touching_0;
  eo.parameter_blocks = removed;
  for (double* b : prior->blocks()) eo.parameter_blocks.push_back(b);
  ceres::CRSMatrix crs;
  std::vector<double> residuals;
  double cost = 0.0;
  ASSERT_TRUE(problem.Evaluate(eo, &cost, &residuals, nullptr, &crs));
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int k = crs.rows[r]; k < crs.rows[r + 1]; ++k) J(r, crs.cols[k]) = crs.values[k];
  }
  const Eigen::VectorXd res = Eigen::Map<Eigen::VectorXd>(residuals.data(), static_cast<long>(residuals.size()));
  const Eigen::MatrixXd H = J.transpose() * J;
  const Eigen::VectorXd g = J.transpose() * res;
  const int m = 15;
  const int k = static_cast<int>(H.rows()) - m;
  const Eigen::MatrixXd Hmm_inv = H.topLeftCorner(m, m).inverse();
  const Eigen::MatrixXd Hs = H.bottomRightCorner(k, k) - H.bottomLeftCorner(k, m) * Hmm_inv * H.topRightCorner(m, k);
  const Eigen::VectorXd gs = g.tail(k) - H.bottomLeftCorner(k, m) * Hmm_inv * g.head(m);

  const Eigen::MatrixXd Hp = prior->jacobian().transpose() * prior->jacobian();
  const Eigen::VectorXd gp = prior->jacobian().transpose() * prior->offset();
  ASSERT_EQ(Hp.rows(), k);
  EXPECT_LT((Hp - Hs).cwiseAbs().maxCoeff(), 1e-6 * Hs.cwiseAbs().maxCoeff());
  EXPECT_LT((gp - gs).cwiseAbs().maxCoeff(), 1e-6 * std::max(1.0, gs.cwiseAbs().maxCoeff()));

  // And the prior's own Jacobians match numerical ones away from the linearization point.
  std::vector<std::vector<double>> values;
  for (double* b : prior->blocks()) values.emplace_back(b, b + problem.ParameterBlockSize(b));
  geometry::PoseManifold pm;
  Eigen::Matrix<double, 6, 1> d;
  d << 0.2, -0.1, 0.3, 0.5, -0.2, 0.1;
  for (auto& v : values) {
    if (v.size() == 7) {
      std::vector<double> moved(7);
      pm.Plus(v.data(), d.data(), moved.data());
      v = moved;
    } else {
      for (double& x : v) x += 0.05;
    }
  }
  EXPECT_LT(testing::max_jacobian_error(*prior, values, 1e-7), 1e-5);
}

}  // namespace
}  // namespace plumbline::estimation
