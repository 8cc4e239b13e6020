#pragma once
// Marginalization of parameter blocks into a linear prior (Schur complement, first-estimate Jacobians).
//
// The factors touching the blocks m to remove are linearized once at the current estimate x0 (in the
// tangent space, robust losses applied through Ceres's own corrector): with stacked whitened residuals r
// and Jacobians J, H = J^T J and g = J^T r, partitioned into the removed blocks m and the kept blocks k:
//   H* = H_kk - H_km H_mm^+ H_mk,   g* = g_k - H_km H_mm^+ g_m        (the Schur complement)
// (H_mm^+ its inverse by Cholesky where H_mm is clearly definite, else a pseudo-inverse, so an
// unobservable direction of m never breaks it). H* = V diag(l) V^T is
// factored into the prior's residual
//   r_prior(x) = e + J* (x [-] x0),   J* = diag(sqrt(l)) V^T,   e = diag(1/sqrt(l)) V^T g*
// over the positive eigenvalues l, so 1/2 |r_prior|^2 reproduces the quadratic 1/2 dx^T H* dx + g*^T dx
// up to a constant. J* stays fixed at x0 (first-estimate Jacobians, as in OKVIS and VINS-Mono): the prior
// never relinearizes, which keeps the information it carries consistent with the removed factors.
// Minus is the manifold's: PoseManifold for 7-blocks with a 6-tangent, subtraction otherwise; the
// prior's Jacobian includes Jr^-1 of its rotation error, so it is exact away from x0 as well.

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <ceres/cost_function.h>
#include <ceres/problem.h>

namespace plumbline::estimation {

class LinearPrior final : public ceres::CostFunction {
 public:
  /// blocks: the kept parameter blocks (pointers into the caller's storage); x0 their values at
  /// linearization; J (rank x sum of tangent sizes) and e (rank) as above.
  LinearPrior(std::vector<double*> blocks, std::vector<int> tangent_sizes, std::vector<Eigen::VectorXd> x0,
              Eigen::MatrixXd J, Eigen::VectorXd e);

  /// A prior at the blocks' current values with the given square-root information (the first node).
  static std::unique_ptr<LinearPrior> from_sqrt_information(std::vector<double*> blocks,
                                                            std::vector<int> ambient_sizes,
                                                            std::vector<int> tangent_sizes,
                                                            Eigen::MatrixXd sqrt_information);

  const std::vector<double*>& blocks() const { return blocks_; }
  const Eigen::MatrixXd& jacobian() const { return J_; }
  const Eigen::VectorXd& offset() const { return e_; }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  std::vector<double*> blocks_;
  std::vector<int> tangent_sizes_;
  std::vector<Eigen::VectorXd> x0_;
  Eigen::MatrixXd J_;
  Eigen::VectorXd e_;
};

/// Linearizes `factors` (every residual block touching a block of `removed`, including any previous
/// prior) and returns the prior on the other blocks they touch. The caller then removes the factors and
/// the blocks from the problem and adds the prior. Returns nullptr when nothing is kept.
std::unique_ptr<LinearPrior> marginalize(const ceres::Problem& problem,
                                         const std::vector<ceres::ResidualBlockId>& factors,
                                         const std::vector<double*>& removed);

}  // namespace plumbline::estimation
