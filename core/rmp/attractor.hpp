#pragma once
// The generic attractor of the paper's policies: soft normalization and the damped attractor (SPEC 4).
//
//   h(z) = z + c log(1 + exp(-2 c z))          (Ratliff et al. 2018, soft-normalization)
//   s(z) = z / h(|z|)                          (vector z; |s(z)| < 1, s(z) -> z/|z| for |z| >> c)
//   f    = alpha s(x_0 - x) - beta xdot        (attractor toward x_0)
// The paper prints S(z) = z / (|z| + gamma log(1 + exp(gamma |z|))) and f = alpha S(x - x_0) - beta:
// both are typos (SPEC 4). That denominator grows like (1 + gamma^2)|z|, so |S| tends to 1/(1 + gamma^2)
// rather than 1, and S(x - x_0) pushes away from the target. This file implements the canonical form.
//
// Shape: h(0) = c ln 2 > 0, so s is finite and continuous at zero, and behaves like z / (c ln 2) there
// (a linear spring of gain alpha / (c ln 2) near the target); h(z) > z for every z >= 0, so |s| < 1 and
// |f| <= alpha + beta |xdot|; for |z| >> c, |s| -> 1 and the policy pulls with the constant acceleration
// alpha, so the approach speed saturates near alpha / beta. Choose c in the task's units (meters or
// radians): it is the size of the linear region around the target.
//
// Numerics: h is only evaluated at |z| >= 0 with c > 0, so exp(-2 c z) lies in (0, 1] and log1p of it never
// overflows; for large c z it underflows to 0 and h(z) = z exactly.

#include <Eigen/Core>

namespace plumbline::rmp {

/// Tuning of one attractor.
struct AttractorParams {
  double alpha = 1.0;  ///< acceleration far from the target [task units / s^2]
  double beta = 1.0;   ///< velocity damping [1/s]
  double c = 0.01;     ///< soft-normalization scale: size of the linear region [task units]
};

/// softplus(y) = log(1 + exp(y)) without overflow for large y or loss of precision for very negative y.
double softplus(double y);

/// h(z) = z + c log(1 + exp(-2 c z)) for c > 0.
double soft_normalization_h(double z, double c);

/// s(z) = z / h(|z|).
template <int N>
Eigen::Matrix<double, N, 1> soft_normalize(const Eigen::Matrix<double, N, 1>& z, double c) {
  return z / soft_normalization_h(z.norm(), c);
}

/// f = alpha s(x_0 - x) - beta xdot, given the error e = x_0 - x.
template <int N>
Eigen::Matrix<double, N, 1> attractor_accel(const Eigen::Matrix<double, N, 1>& error,
                                            const Eigen::Matrix<double, N, 1>& xdot, const AttractorParams& p) {
  return p.alpha * soft_normalize<N>(error, p.c) - p.beta * xdot;
}

/// The scalar attractor, for one-dimensional tasks.
double attractor_accel(double error, double xdot, const AttractorParams& p);

}  // namespace plumbline::rmp
