#pragma once
// Checks a cost function's analytic Jacobians in the tangent space against central differences through
// the blocks' manifolds (PoseManifold for 7-blocks, Euclidean otherwise).
#include <vector>

#include <Eigen/Core>
#include <ceres/cost_function.h>
#include <gtest/gtest.h>

#include "core/geometry/ceres_manifolds.hpp"

namespace plumbline::estimation::testing {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Returns the largest absolute difference between analytic and numerical tangent Jacobians,
/// relative to max(1, |J|).
inline double max_jacobian_error(const ceres::CostFunction& cost, std::vector<std::vector<double>> blocks,
                                 double h = 1e-6) {
  const geometry::PoseManifold pose_manifold;
  const int m = cost.num_residuals();
  const auto& sizes = cost.parameter_block_sizes();
  std::vector<const double*> params;
  for (auto& b : blocks) params.push_back(b.data());
  std::vector<RowMatrix> Ja(blocks.size());
  std::vector<double*> jac;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    Ja[i].resize(m, sizes[i]);
    jac.push_back(Ja[i].data());
  }
  Eigen::VectorXd r0(m);
  EXPECT_TRUE(cost.Evaluate(params.data(), r0.data(), jac.data()));
  double worst = 0.0;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    const bool pose = sizes[i] == 7;
    const int t = pose ? 6 : sizes[i];
    RowMatrix J_tangent = Ja[i];
    if (pose) {
      RowMatrix P(7, 6);
      pose_manifold.PlusJacobian(blocks[i].data(), P.data());
      J_tangent = Ja[i] * P;
    }
    RowMatrix J_num(m, t);
    for (int k = 0; k < t; ++k) {
      std::vector<double> xp = blocks[i];
      std::vector<double> xm = blocks[i];
      Eigen::VectorXd d = Eigen::VectorXd::Zero(t);
      d[k] = h;
      if (pose) {
        pose_manifold.Plus(blocks[i].data(), d.data(), xp.data());
        d[k] = -h;
        pose_manifold.Plus(blocks[i].data(), d.data(), xm.data());
      } else {
        xp[k] += h;
        xm[k] -= h;
      }
      Eigen::VectorXd rp(m);
      Eigen::VectorXd rm(m);
      std::vector<const double*> pp = params;
      pp[i] = xp.data();
      cost.Evaluate(pp.data(), rp.data(), nullptr);
      pp[i] = xm.data();
      cost.Evaluate(pp.data(), rm.data(), nullptr);
      J_num.col(k) = (rp - rm) / (2.0 * h);
    }
    const double scale = std::max(1.0, J_tangent.cwiseAbs().maxCoeff());
    worst = std::max(worst, (J_tangent - J_num).cwiseAbs().maxCoeff() / scale);
  }
  return worst;
}

}  // namespace plumbline::estimation::testing
