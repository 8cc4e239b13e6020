#pragma once
// The rotation group SO(3) on Eigen, in the right-perturbation convention of Forster et al.
//
// A rotation R is perturbed on the right, R (+) d = R * Exp(d), and the difference of two rotations is
// R1 (-) R0 = Log(R0^T * R1), so that (R (+) d) (-) R = d for |d| < pi. This is the convention of
//   [1] C. Forster, L. Carlone, F. Dellaert, D. Scaramuzza, "On-Manifold Preintegration for Real-Time
//       Visual-Inertial Odometry", IEEE T-RO 2016 (Eq. 2-8 for Exp, Log and the Jacobians).
//   [2] T. Barfoot, "State Estimation for Robotics", 2017, section 7.1 (series expansions).
//
// Tangent vectors are rotation vectors phi (axis times angle, radians). For theta = |phi|:
//   Exp(phi)   = I + sin(theta)/theta hat(phi) + (1 - cos(theta))/theta^2 hat(phi)^2           [1, Eq. 3]
//   Jr(phi)    = I - (1 - cos(theta))/theta^2 hat(phi) + (theta - sin(theta))/theta^3 hat(phi)^2  [1, Eq. 8]
//   Jr^-1(phi) = I + 1/2 hat(phi) + (1/theta^2 - (1 + cos(theta))/(2 theta sin(theta))) hat(phi)^2
//   Jl(phi)    = Jr(-phi) = R Jr(phi),  Jl^-1(phi) = Jr^-1(-phi).
// The right Jacobian satisfies Exp(phi + d) ~= Exp(phi) Exp(Jr(phi) d) and
// Log(Exp(phi) Exp(d)) ~= phi + Jr^-1(phi) d; the left one the same with the perturbation on the left.
//
// Invariants (checked over seeded random samples in tests/core/geometry): Exp(Log(R)) = R, Log(Exp(phi)) =
// phi for |phi| < pi, Jr^-1 Jr = I. Near zero the coefficients switch to their Taylor series; near pi,
// Log goes through the unit quaternion (atan2 of its vector norm and scalar), which stays accurate where
// the trace formula loses all precision.

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace plumbline::geometry {

using Matrix3 = Eigen::Matrix3d;
using Vector3 = Eigen::Vector3d;
using Quaternion = Eigen::Quaterniond;

/// The skew-symmetric matrix with hat(a) * b = a x b.
Matrix3 hat(const Vector3& a);

/// The inverse of Hat: the vector of a skew-symmetric matrix (its symmetric part is ignored).
Vector3 vee(const Matrix3& m);

/// Exponential map of a rotation vector [rad] to a rotation matrix.
Matrix3 exp_so3(const Vector3& phi);

/// Exponential map to a unit quaternion (same rotation as ExpSO3).
Quaternion exp_quaternion(const Vector3& phi);

/// Logarithm of a rotation matrix: the rotation vector with angle in [0, pi]. The input must be a
/// rotation (orthonormal, det +1) to within rounding.
Vector3 log_so3(const Matrix3& R);

/// Logarithm of a unit quaternion (q and -q give the same result, angle in [0, pi]).
Vector3 log_quaternion(const Quaternion& q);

/// Right Jacobian Jr(phi) of SO(3) [1, Eq. 8].
Matrix3 right_jacobian_so3(const Vector3& phi);

/// Inverse of the right Jacobian; defined for |phi| < 2 pi.
Matrix3 right_jacobian_inverse_so3(const Vector3& phi);

/// Left Jacobian Jl(phi) = Jr(-phi).
Matrix3 left_jacobian_so3(const Vector3& phi);

/// Inverse of the left Jacobian, Jl^-1(phi) = Jr^-1(-phi).
Matrix3 left_jacobian_inverse_so3(const Vector3& phi);

/// R (+) d = R * Exp(d): the right perturbation of [1].
Matrix3 box_plus(const Matrix3& R, const Vector3& d);

/// R1 (-) R0 = Log(R0^T * R1), so box_minus(box_plus(R, d), R) = d for |d| < pi.
Vector3 box_minus(const Matrix3& R1, const Matrix3& R0);

/// Projects a nearly orthonormal matrix onto SO(3) (closest rotation in the Frobenius norm).
Matrix3 normalize_rotation(const Matrix3& M);

/// The heading of R: the angle of its x axis projected on the frame's horizontal plane [rad].
double yaw_of(const Matrix3& R);

/// The rotation by `yaw` about z.
Matrix3 rotation_z(double yaw);

}  // namespace plumbline::geometry
