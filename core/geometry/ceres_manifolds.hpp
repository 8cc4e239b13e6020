#pragma once
// Ceres manifolds for rotations and poses in the right-perturbation convention of so3.hpp.
//
// Ceres 2.1's own QuaternionManifold and EigenQuaternionManifold perturb on the left with a full-angle
// tangent (q' = [cos|d|, sin|d| d/|d|] * q), which does not match the Jacobians of Forster et al. 2016
// that the estimator's factors are written in. These manifolds use
//   Plus(q, d)  = q * Exp(d)          Minus(q1, q0) = Log(q0^-1 * q1)
// with d a rotation vector [rad] (full angle). Storage follows Eigen: a quaternion is [x, y, z, w], so
// a parameter block maps directly onto Eigen::Map<Eigen::Quaterniond>.
//
// PoseManifold is the product SO(3) x R^3 (not SE(3)): ambient [qx, qy, qz, qw, px, py, pz], tangent
// [dphi; dp] with R' = R Exp(dphi), p' = p + dp. Keeping the translation update in the parent frame makes
// the factors' Jacobians with respect to position trivial, as in Forster's position parameter blocks.
//
// Invariants (checked with ceres/manifold_test_utils.h on seeded samples): Plus(x, 0) = x,
// Minus(Plus(x, d), x) = d for |d| < pi, Plus(x, Minus(y, x)) = y, and the analytic Plus and Minus
// Jacobians match numerical differentiation; MinusJacobian * PlusJacobian = I at every x.

#include <ceres/manifold.h>

namespace plumbline::geometry {

class SO3Manifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 4; }
  int TangentSize() const override { return 3; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;
};

class PoseManifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return 7; }
  int TangentSize() const override { return 6; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override;
  bool PlusJacobian(const double* x, double* jacobian) const override;
  bool Minus(const double* y, const double* x, double* y_minus_x) const override;
  bool MinusJacobian(const double* x, double* jacobian) const override;

 private:
  SO3Manifold rotation_;
};

}  // namespace plumbline::geometry
