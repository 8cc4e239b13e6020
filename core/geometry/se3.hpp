#pragma once
// The rigid-motion group SE(3) on Eigen, in the right-perturbation convention (Forster et al. 2016).
//
// A twist xi = [phi; rho] (6-vector, rotation first as in GTSAM's Pose3): phi a rotation vector [rad],
// rho the translational part [m]. With Jl the left Jacobian of SO(3):
//   Exp(xi) = (exp_so3(phi), Jl(phi) rho),   Log(X) = (phi = log_so3(R), rho = Jl(phi)^-1 p).
//   X (+) xi = X * Exp(xi),   X1 (-) X0 = Log(X0^-1 * X1).
// Jacobians of SE(3) in this ordering (Barfoot 2017, Eq. 7.85-7.86, reordered):
//   Jl(xi) = [Jl(phi) 0; Q(rho, phi) Jl(phi)],   Jr(xi) = Jl(-xi),
//   Jl(xi)^-1 = [Jl^-1 0; -Jl^-1 Q Jl^-1  Jl^-1],
// satisfying Exp(xi + d) ~= Exp(xi) Exp(Jr(xi) d) ~= Exp(Jl(xi) d) Exp(xi).
// References:
//   [1] C. Forster et al., "On-Manifold Preintegration for Real-Time Visual-Inertial Odometry", T-RO 2016.
//   [2] T. Barfoot, "State Estimation for Robotics", 2017, section 7.1.8 (the Q matrix, Eq. 7.86).

#include <Eigen/Core>

#include "core/geometry/rigid_transform.hpp"

namespace plumbline::geometry {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix6 = Eigen::Matrix<double, 6, 6>;

/// The 4x4 matrix of a twist: [hat(phi) rho; 0 0].
Eigen::Matrix4d hat_se3(const Vector6& xi);

/// The twist of a 4x4 matrix of the Lie algebra (inverse of HatSE3).
Vector6 vee_se3(const Eigen::Matrix4d& m);

RigidTransform exp_se3(const Vector6& xi);

/// The twist with rotation angle in [0, pi].
Vector6 log_se3(const RigidTransform& X);

/// The adjoint Ad_X with Exp(Ad_X xi) = X Exp(xi) X^-1 (rotation-first ordering).
Matrix6 adjoint_se3(const RigidTransform& X);

Matrix6 left_jacobian_se3(const Vector6& xi);
Matrix6 left_jacobian_inverse_se3(const Vector6& xi);
Matrix6 right_jacobian_se3(const Vector6& xi);
Matrix6 right_jacobian_inverse_se3(const Vector6& xi);

/// X (+) xi = X * Exp(xi).
RigidTransform box_plus(const RigidTransform& X, const Vector6& xi);

/// X1 (-) X0 = Log(X0^-1 * X1).
Vector6 box_minus(const RigidTransform& X1, const RigidTransform& X0);

}  // namespace plumbline::geometry
