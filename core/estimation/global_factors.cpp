#include "core/estimation/global_factors.hpp"

#include "core/estimation/state_blocks.hpp"
#include "core/geometry/so3.hpp"

namespace plumbline::estimation {

using Eigen::Matrix3d;
using Eigen::Vector3d;

ReferenceFrameFactor::ReferenceFrameFactor(const Vector3d& p_BP_measured, const Vector3d& p_OP, double sigma)
    : p_BP_(p_BP_measured), p_OP_(p_OP), inv_sigma_(1.0 / sigma) {}

bool ReferenceFrameFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Matrix3d R_BO = pose_rotation(parameters[0]);
  const Vector3d p_BO = pose_translation(parameters[0]);
  Eigen::Map<Vector3d>{residuals} = inv_sigma_ * (p_BP_ - (p_BO + R_BO * p_OP_));
  if (jacobians != nullptr && jacobians[0] != nullptr) {
    Eigen::Matrix<double, 3, 6> J;
    J << inv_sigma_ * R_BO * geometry::hat(p_OP_), -inv_sigma_ * Matrix3d::Identity();
    pose_jacobian_to_ambient<3>(parameters[0], J, jacobians[0]);
  }
  return true;
}

IdentityBetweenFactor::IdentityBetweenFactor(double sigma_rotation, double sigma_translation)
    : inv_sigma_rotation_(1.0 / sigma_rotation), inv_sigma_translation_(1.0 / sigma_translation) {}

bool IdentityBetweenFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Matrix3d R_a = pose_rotation(parameters[0]);
  const Matrix3d R_b = pose_rotation(parameters[1]);
  const Vector3d r_R = geometry::log_so3(R_a.transpose() * R_b);
  Eigen::Map<Eigen::Matrix<double, 6, 1>> r(residuals);
  r << inv_sigma_rotation_ * r_R,
      inv_sigma_translation_ * (pose_translation(parameters[1]) - pose_translation(parameters[0]));
  if (jacobians == nullptr) return true;
  const Matrix3d Jr_inv = geometry::right_jacobian_inverse_so3(r_R);
  if (jacobians[0] != nullptr) {
    Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Zero();
    J.block<3, 3>(0, 0) = -inv_sigma_rotation_ * Jr_inv * R_b.transpose() * R_a;
    J.block<3, 3>(3, 3) = -inv_sigma_translation_ * Matrix3d::Identity();
    pose_jacobian_to_ambient<6>(parameters[0], J, jacobians[0]);
  }
  if (jacobians[1] != nullptr) {
    Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Zero();
    J.block<3, 3>(0, 0) = inv_sigma_rotation_ * Jr_inv;
    J.block<3, 3>(3, 3) = inv_sigma_translation_ * Matrix3d::Identity();
    pose_jacobian_to_ambient<6>(parameters[1], J, jacobians[1]);
  }
  return true;
}

}  // namespace plumbline::estimation
