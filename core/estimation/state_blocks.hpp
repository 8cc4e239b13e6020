#pragma once
// The parameter blocks of the estimator's Ceres problems and the step from tangent-space Jacobians to the
// ambient ones Ceres asks a cost function for.
//
// Blocks: pose [qx, qy, qz, qw, px, py, pz] on geometry::PoseManifold (R' = R Exp(dphi), p' = p + dp),
// velocity [m/s] and bias [b_a (m/s^2), b_g (rad/s)] in R^n. Every factor derives its Jacobians with
// respect to the tangent [dphi, dp] (Forster's right perturbation). Ceres multiplies the ambient Jacobian
// by the manifold's PlusJacobian; since MinusJacobian * PlusJacobian = I (ceres_manifolds.hpp), handing
// Ceres J_tangent * MinusJacobian(x) yields exactly J_tangent after that product.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/geometry/rigid_transform.hpp"

namespace plumbline::estimation {

constexpr int kPoseSize = 7;
constexpr int kPoseTangentSize = 6;
constexpr int kVelocitySize = 3;
constexpr int kBiasSize = 6;

/// Rotation of a pose block (the stored quaternion need not be exactly unit: it is normalized).
inline Eigen::Matrix3d pose_rotation(const double* pose) {
  return Eigen::Map<const Eigen::Quaterniond>(pose).normalized().toRotationMatrix();
}
inline Eigen::Vector3d pose_translation(const double* pose) { return Eigen::Map<const Eigen::Vector3d>(pose + 4); }

inline geometry::RigidTransform pose_from_block(const double* pose) {
  return geometry::RigidTransform(Eigen::Map<const Eigen::Quaterniond>(pose), pose_translation(pose));
}

inline void pose_to_block(const geometry::RigidTransform& X, double* pose) {
  const Eigen::Quaterniond q = X.quaternion().normalized();
  pose[0] = q.x();
  pose[1] = q.y();
  pose[2] = q.z();
  pose[3] = q.w();
  Eigen::Map<Eigen::Vector3d>(pose + 4) = X.translation();
}

/// Writes J_tangent (rows x 6) * MinusJacobian(pose) (6 x 7) to a row-major rows x 7 array.
template <int Rows>
void pose_jacobian_to_ambient(const double* pose, const Eigen::Matrix<double, Rows, 6>& J_tangent, double* out) {
  const Eigen::Map<const Eigen::Quaterniond> q(pose);
  Eigen::Matrix<double, 3, 4> Mq;
  Eigen::Matrix3d hv;
  hv << 0.0, -q.z(), q.y(), q.z(), 0.0, -q.x(), -q.y(), q.x(), 0.0;
  Mq.leftCols<3>() = 2.0 * (q.w() * Eigen::Matrix3d::Identity() - hv);
  Mq.col(3) = -2.0 * q.vec();
  Eigen::Map<Eigen::Matrix<double, Rows, 7, Eigen::RowMajor>> J(out);
  J.template leftCols<4>() = J_tangent.template leftCols<3>() * Mq;
  J.template rightCols<3>() = J_tangent.template rightCols<3>();
}

}  // namespace plumbline::estimation
