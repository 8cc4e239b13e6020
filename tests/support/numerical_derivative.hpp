#pragma once
// Central-difference Jacobians for checking analytic ones: J(:, i) = (f(x + h e_i) - f(x - h e_i)) / 2h.
// Truncation error is O(h^2); with h = 1e-6 and functions of unit scale the result is good to ~1e-8.

#include <Eigen/Core>

namespace plumbline::testing {

/// Jacobian of f: R^N -> R^M at x, where f returns an Eigen vector of fixed size M.
template <int M, int N, typename F>
Eigen::Matrix<double, M, N> numerical_jacobian(const F& f, const Eigen::Matrix<double, N, 1>& x,
                                              double h = 1e-6) {
  Eigen::Matrix<double, M, N> J;
  for (int i = 0; i < N; ++i) {
    Eigen::Matrix<double, N, 1> xp = x;
    Eigen::Matrix<double, N, 1> xm = x;
    xp[i] += h;
    xm[i] -= h;
    J.col(i) = (f(xp) - f(xm)) / (2.0 * h);
  }
  return J;
}

}  // namespace plumbline::testing
