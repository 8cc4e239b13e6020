#include "core/estimation/local_factors.hpp"

#include <Eigen/Cholesky>

#include "core/estimation/state_blocks.hpp"
#include "core/geometry/so3.hpp"

namespace plumbline::estimation {

using geometry::hat;
using geometry::log_so3;
using geometry::right_jacobian_inverse_so3;
using geometry::right_jacobian_so3;
using Eigen::Matrix3d;
using Eigen::Vector3d;

Eigen::MatrixXd sqrt_information(const Eigen::MatrixXd& covariance, double floor) {
  Eigen::MatrixXd cov = 0.5 * (covariance + covariance.transpose());
  cov.diagonal().array() += floor;
  const Eigen::MatrixXd info = cov.inverse();
  const Eigen::LLT<Eigen::MatrixXd> llt(0.5 * (info + info.transpose()));
  return llt.matrixU();
}

ImuFactor::ImuFactor(const ImuPreintegration* preintegration, double gravity)
    : pre_(preintegration), g_O_(0.0, 0.0, -gravity) {
  refresh();
}

void ImuFactor::refresh() {
  sqrt_info_ = sqrt_information(pre_->covariance().topLeftCorner<9, 9>());
  sqrt_info_transposed_ = sqrt_info_.transpose();
}

bool ImuFactor::evaluate_tangent(double const* const* parameters, double* residuals, TangentJacobian* Wt) const {
  const Matrix3d R_i = pose_rotation(parameters[0]);
  const Vector3d p_i = pose_translation(parameters[0]);
  const Eigen::Map<const Vector3d> v_i(parameters[1]);
  const Eigen::Map<const Vector6> b_i(parameters[2]);
  const Matrix3d R_j = pose_rotation(parameters[3]);
  const Vector3d p_j = pose_translation(parameters[3]);
  const Eigen::Map<const Vector3d> v_j(parameters[4]);
  const double dt = pre_->dt();

  const ImuBias bias = ImuBias::from_vector(b_i);
  const Vector3d dbg = bias.gyro - pre_->bias_bar().gyro;
  const Vector3d dR_corr_phi = pre_->dR_dbg() * dbg;
  const Matrix3d dR_c = pre_->delta_R() * geometry::exp_so3(dR_corr_phi);
  const Matrix3d E = dR_c.transpose() * R_i.transpose() * R_j;
  const Vector3d r_R = log_so3(E);
  const Vector3d u_v = R_i.transpose() * (v_j - v_i - g_O_ * dt);
  const Vector3d u_p = R_i.transpose() * (p_j - p_i - v_i * dt - 0.5 * g_O_ * dt * dt);
  Eigen::Matrix<double, 9, 1> r;
  r << r_R, u_v - pre_->corrected_delta_v(bias), u_p - pre_->corrected_delta_p(bias);
  Eigen::Map<Eigen::Matrix<double, 9, 1>>{residuals} = sqrt_info_ * r;
  if (Wt == nullptr) return true;

  const Matrix3d Jr_inv = right_jacobian_inverse_so3(r_R);
  const Matrix3d R_iT = R_i.transpose();
  // The tangent Jacobian on [pose_i, v_i, b_i, pose_j, v_j] (9 x 24), whitened as one product of its
  // transpose (whole packets over its 24 rows) with sqrt_info^T.
  Eigen::Matrix<double, 9, 24> J = Eigen::Matrix<double, 9, 24>::Zero();
  J.block<3, 3>(0, 0) = -Jr_inv * R_j.transpose() * R_i;
  J.block<3, 3>(3, 0) = hat(u_v);
  J.block<3, 3>(6, 0) = hat(u_p);
  J.block<3, 3>(6, 3) = -R_iT;
  J.block<3, 3>(3, 6) = -R_iT;
  J.block<3, 3>(6, 6) = -R_iT * dt;
  J.block<3, 3>(0, 12) = -Jr_inv * E.transpose() * right_jacobian_so3(dR_corr_phi) * pre_->dR_dbg();
  J.block<3, 3>(3, 9) = -pre_->dv_dba();
  J.block<3, 3>(3, 12) = -pre_->dv_dbg();
  J.block<3, 3>(6, 9) = -pre_->dp_dba();
  J.block<3, 3>(6, 12) = -pre_->dp_dbg();
  J.block<3, 3>(0, 15) = Jr_inv;
  J.block<3, 3>(6, 18) = R_iT;
  J.block<3, 3>(3, 21) = R_iT;
  const Eigen::Matrix<double, 24, 9> Jt = J.transpose();
  Wt->noalias() = Jt.lazyProduct(sqrt_info_transposed_);
  return true;
}

bool ImuFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  if (jacobians == nullptr) return evaluate_tangent(parameters, residuals, nullptr);
  TangentJacobian Wt;
  evaluate_tangent(parameters, residuals, &Wt);
  const auto pose = [&](int col, int block) {
    pose_jacobian_to_ambient<9>(parameters[block], Eigen::Matrix<double, 9, 6>(Wt.middleRows<6>(col).transpose()),
                                jacobians[block]);
  };
  if (jacobians[0] != nullptr) pose(0, 0);
  if (jacobians[1] != nullptr) {
    Eigen::Map<Eigen::Matrix<double, 3, 9>>{jacobians[1]} = Wt.middleRows<3>(6);  // row-major 9 x 3
  }
  if (jacobians[2] != nullptr) Eigen::Map<Eigen::Matrix<double, 6, 9>>{jacobians[2]} = Wt.middleRows<6>(9);
  if (jacobians[3] != nullptr) pose(15, 3);
  if (jacobians[4] != nullptr) Eigen::Map<Eigen::Matrix<double, 3, 9>>{jacobians[4]} = Wt.bottomRows<3>();
  return true;
}

BiasRandomWalkFactor::BiasRandomWalkFactor(const ImuNoiseParams& noise, double dt) {
  const double sqrt_dt = std::sqrt(dt);
  inv_sigma_ << Vector3d::Constant(1.0 / (noise.accel_bias_random_walk * sqrt_dt)),
      Vector3d::Constant(1.0 / (noise.gyro_bias_random_walk * sqrt_dt));
}

bool BiasRandomWalkFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Eigen::Map<const Vector6> b_i(parameters[0]);
  const Eigen::Map<const Vector6> b_j(parameters[1]);
  Eigen::Map<Vector6>{residuals} = inv_sigma_.cwiseProduct(b_j - b_i);
  if (jacobians == nullptr) return true;
  using Matrix6R = Eigen::Matrix<double, 6, 6, Eigen::RowMajor>;
  if (jacobians[0] != nullptr) Eigen::Map<Matrix6R>{jacobians[0]} = -inv_sigma_.asDiagonal().toDenseMatrix();
  if (jacobians[1] != nullptr) Eigen::Map<Matrix6R>{jacobians[1]} = inv_sigma_.asDiagonal().toDenseMatrix();
  return true;
}

VioBetweenFactor::VioBetweenFactor(const geometry::RigidTransform& X_V1V2_measured,
                                   const geometry::RigidTransform& X_IV, double sigma_rotation,
                                   double sigma_translation)
    : R_Z_(X_V1V2_measured.rotation()),
      p_Z_(X_V1V2_measured.translation()),
      R_IV_(X_IV.rotation()),
      p_IV_(X_IV.translation()),
      inv_sigma_rotation_(1.0 / sigma_rotation),
      inv_sigma_translation_(1.0 / sigma_translation) {}

bool VioBetweenFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Matrix3d R_1 = pose_rotation(parameters[0]);
  const Vector3d p_1 = pose_translation(parameters[0]);
  const Matrix3d R_2 = pose_rotation(parameters[1]);
  const Vector3d p_2 = pose_translation(parameters[1]);
  // Predicted X_V1V2 = (X_O1 X_IV)^-1 (X_O2 X_IV); w is the displacement of V expressed in I(k).
  const Matrix3d R_1T = R_1.transpose();
  const Vector3d w = R_1T * (R_2 * p_IV_ + p_2 - p_1);
  const Matrix3d R_pred = R_IV_.transpose() * R_1T * R_2 * R_IV_;
  const Vector3d p_pred = R_IV_.transpose() * (w - p_IV_);
  const Matrix3d R_E = R_Z_.transpose() * R_pred;
  const Vector3d r_R = log_so3(R_E);
  const Vector3d r_p = R_Z_.transpose() * (p_pred - p_Z_);
  Eigen::Map<Vector6> r(residuals);
  r << inv_sigma_rotation_ * r_R, inv_sigma_translation_ * r_p;
  if (jacobians == nullptr) return true;
  const Matrix3d Jr_inv = right_jacobian_inverse_so3(r_R);
  const Matrix3d A = R_Z_.transpose() * R_IV_.transpose();
  if (jacobians[0] != nullptr) {
    Eigen::Matrix<double, 6, 6> J;
    J.block<3, 3>(0, 0) = -inv_sigma_rotation_ * Jr_inv * R_IV_.transpose() * R_2.transpose() * R_1;
    J.block<3, 3>(0, 3).setZero();
    J.block<3, 3>(3, 0) = inv_sigma_translation_ * A * hat(w);
    J.block<3, 3>(3, 3) = -inv_sigma_translation_ * A * R_1T;
    pose_jacobian_to_ambient<6>(parameters[0], J, jacobians[0]);
  }
  if (jacobians[1] != nullptr) {
    Eigen::Matrix<double, 6, 6> J;
    J.block<3, 3>(0, 0) = inv_sigma_rotation_ * Jr_inv * R_IV_.transpose();
    J.block<3, 3>(0, 3).setZero();
    J.block<3, 3>(3, 0) = -inv_sigma_translation_ * A * R_1T * R_2 * hat(p_IV_);
    J.block<3, 3>(3, 3) = inv_sigma_translation_ * A * R_1T;
    pose_jacobian_to_ambient<6>(parameters[1], J, jacobians[1]);
  }
  return true;
}

VioAbsoluteFactor::VioAbsoluteFactor(const geometry::RigidTransform& X_OV_measured,
                                     const geometry::RigidTransform& X_IV, double sigma_yaw,
                                     double sigma_translation)
    : R_OV_(X_OV_measured.rotation()),
      p_OV_(X_OV_measured.translation()),
      R_IV_(X_IV.rotation()),
      p_IV_(X_IV.translation()),
      inv_sigma_yaw_(1.0 / sigma_yaw),
      inv_sigma_translation_(1.0 / sigma_translation) {}

bool VioAbsoluteFactor::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const Matrix3d R = pose_rotation(parameters[0]);
  const Vector3d p = pose_translation(parameters[0]);
  // Left error in O: R_OI R_IV = E R_OV, so its z component is the yaw difference about O's vertical.
  const Matrix3d E = R * R_IV_ * R_OV_.transpose();
  const Vector3d e = log_so3(E);
  Eigen::Map<Eigen::Vector4d> r(residuals);
  r[0] = inv_sigma_yaw_ * e.z();
  r.tail<3>() = inv_sigma_translation_ * (p + R * p_IV_ - p_OV_);
  if (jacobians == nullptr || jacobians[0] == nullptr) return true;
  // R Exp(dphi) R_IV R_OV^T = E Exp(R_OV R_IV^T dphi).
  Eigen::Matrix<double, 4, 6> J = Eigen::Matrix<double, 4, 6>::Zero();
  J.block<1, 3>(0, 0) = inv_sigma_yaw_ * (right_jacobian_inverse_so3(e) * R_OV_ * R_IV_.transpose()).row(2);
  J.block<3, 3>(1, 0) = -inv_sigma_translation_ * R * hat(p_IV_);
  J.block<3, 3>(1, 3) = inv_sigma_translation_ * Matrix3d::Identity();
  pose_jacobian_to_ambient<4>(parameters[0], J, jacobians[0]);
  return true;
}

PrismDisplacementFactor::PrismDisplacementFactor(const Vector3d& d_O_measured, const Vector3d& p_IP, double sigma)
    : d_O_(d_O_measured), p_IP_(p_IP), inv_sigma_(1.0 / sigma) {}

bool PrismDisplacementFactor::Evaluate(double const* const* parameters, double* residuals,
                                       double** jacobians) const {
  const Matrix3d R_1 = pose_rotation(parameters[0]);
  const Vector3d p_1 = pose_translation(parameters[0]);
  const Matrix3d R_2 = pose_rotation(parameters[1]);
  const Vector3d p_2 = pose_translation(parameters[1]);
  Eigen::Map<Vector3d>{residuals} = inv_sigma_ * (d_O_ - (p_2 + R_2 * p_IP_ - p_1 - R_1 * p_IP_));
  if (jacobians == nullptr) return true;
  if (jacobians[0] != nullptr) {
    Eigen::Matrix<double, 3, 6> J;
    J << -inv_sigma_ * R_1 * hat(p_IP_), inv_sigma_ * Matrix3d::Identity();
    pose_jacobian_to_ambient<3>(parameters[0], J, jacobians[0]);
  }
  if (jacobians[1] != nullptr) {
    Eigen::Matrix<double, 3, 6> J;
    J << inv_sigma_ * R_2 * hat(p_IP_), -inv_sigma_ * Matrix3d::Identity();
    pose_jacobian_to_ambient<3>(parameters[1], J, jacobians[1]);
  }
  return true;
}

}  // namespace plumbline::estimation
