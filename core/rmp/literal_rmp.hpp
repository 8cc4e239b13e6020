#pragma once
// The paper's literal RMP operators, kept as the reference the natural form (rmp.hpp) is tested against
// and benchmarked with. Each pull-back and the sum use an explicit pseudo-inverse from a complete
// orthogonal decomposition, as the public rmpcpp library does:
//   pull(f, A) = ((J^T A J)^+ J^T A f,  J^T A J)                                            (P-6)
//   sum_i (f_i, A_i) = ((sum_i A_i)^+ sum_i A_i f_i,  sum_i A_i)                          (P-7)
// Not for the control loop: it costs one decomposition per policy plus one for the sum.

#include <Eigen/QR>
#include <vector>

#include "core/rmp/rmp.hpp"

namespace plumbline::rmp::literal {

/// Pseudo-inverse of a symmetric PSD matrix; singular values below `relative_threshold` times the largest
/// count as zero (the same meaning as ResolveTolerances::rank_tolerance).
template <int N>
Matrix<N> pseudo_inverse(const Matrix<N>& M, double relative_threshold = 1e-10) {
  Eigen::CompleteOrthogonalDecomposition<Matrix<N>> cod;
  cod.setThreshold(relative_threshold);
  cod.compute(M);
  return cod.pseudoInverse();
}

/// P-6 literally.
template <int K, int N>
Rmp<N> pull_back(const Rmp<K>& rmp, const Eigen::Matrix<double, K, N>& J) {
  const Matrix<N> M = J.transpose() * rmp.A * J;
  return {pseudo_inverse<N>(M) * (J.transpose() * rmp.A * rmp.f), M};
}

/// P-7 literally. An empty or all-zero sum resolves to zero acceleration.
template <int N>
Rmp<N> sum(const std::vector<Rmp<N>>& rmps) {
  Matrix<N> A = Matrix<N>::Zero();
  Vector<N> Af = Vector<N>::Zero();
  for (const Rmp<N>& r : rmps) {
    A += r.A;
    Af += r.A * r.f;
  }
  if (A.isZero(0.0)) {
    return {Vector<N>::Zero(), A};
  }
  return {pseudo_inverse<N>(A) * Af, A};
}

}  // namespace plumbline::rmp::literal
