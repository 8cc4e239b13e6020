#pragma once
// What Ceres's residual-block evaluation does between a cost function and the normal equations, for the
// dedicated solves of the local smoother and the global graph, which call the same cost functions
// directly: the ambient Jacobian of a pose block times PoseManifold's PlusJacobian (tangent [dphi, dp]),
// and a robust loss applied to residuals and Jacobians by the formulas of Ceres's Corrector
// (ceres/internal/corrector.cc): with s = |r|^2 and rho = loss(s),
//   J <- sqrt(rho') (J - a/s r r^T J),  r <- sqrt(rho') / (1 - a) r,  a = 1 - sqrt(1 + 2 s rho''/rho'),
// the curvature term only where rho'' > 0 (neither Huber nor Cauchy ever has it).

#include <cmath>

#include <Eigen/Core>

namespace plumbline::estimation {

using PosePlusJacobian = Eigen::Matrix<double, 7, 6, Eigen::RowMajor>;

/// J_ambient P for a row-major rows x 7 ambient pose Jacobian; P's translation part is the identity and
/// its off-diagonal blocks are zero (PoseManifold), so only the quaternion columns are multiplied.
template <int Rows>
Eigen::Matrix<double, Rows, 6> to_tangent(const double* ambient, const PosePlusJacobian& P) {
  const Eigen::Map<const Eigen::Matrix<double, Rows, 7, Eigen::RowMajor>> J(ambient);
  Eigen::Matrix<double, Rows, 6> out;
  out.template leftCols<3>().noalias() = J.template leftCols<4>() * P.topLeftCorner<4, 3>();
  out.template rightCols<3>() = J.template rightCols<3>();
  return out;
}

/// Applies the loss (rho = loss(s) at s = |r|^2) to r and J in place, as Ceres's Corrector.
template <int Rows, int Cols>
void correct_for_loss(const double rho[3], double s, Eigen::Matrix<double, Rows, 1>& r,
                      Eigen::Matrix<double, Rows, Cols>& J) {
  const double sqrt_rho1 = std::sqrt(rho[1]);
  if (s == 0.0 || rho[2] <= 0.0) {
    J *= sqrt_rho1;
    r *= sqrt_rho1;
    return;
  }
  const double D = 1.0 + 2.0 * s * rho[2] / rho[1];
  const double alpha = 1.0 - std::sqrt(D);
  const double alpha_sq_norm = alpha / s;
  J = sqrt_rho1 * (J - alpha_sq_norm * r * (r.transpose() * J)).eval();
  r *= sqrt_rho1 / (1.0 - alpha);
}

}  // namespace plumbline::estimation
