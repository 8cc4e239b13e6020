#pragma once
// IMU preintegration on the manifold (Forster et al. 2016), with covariance and first-order bias Jacobians.
//
// Between two nodes i and j the gyroscope and accelerometer samples are summarized into increments that do
// not depend on the states at i and j (Forster Eq. 33-35), for samples held constant over their step:
//   dR_{k+1} = dR_k Exp(phi),  phi = (w_k - bg) dt
//   dv_{k+1} = dv_k + dR_k Jl(phi) (a_k - ba) dt
//   dp_{k+1} = dp_k + dv_k dt + dR_k N(phi) (a_k - ba) dt^2,   N(phi) = int_0^1 (1 - s) Exp(s phi) ds
// with the bias estimate b_bar fixed during integration. Forster's Euler step takes Jl = I, N = I/2; the
// exact integrals of the held sample remove the discretization error of a constant twist at the cost of
// one more Jacobian evaluation, and agree with Forster's to first order in phi (his covariance and bias
// Jacobian recursions are used with the same substitution). A later bias b = b_bar + db corrects them to
// first order (Forster Eq. 44): dR(b) = dR Exp(J_R^g db_g), dv(b) = dv + J_v^a db_a + J_v^g db_g, the
// same for dp; the Jacobians follow Forster Appendix B (Eq. 59-62 in recursive form). When |db| exceeds a
// threshold the first-order correction is no longer trusted and the caller re-integrates the stored
// samples with the new bias (as OKVIS and VINS-Mono do).
//
// Covariance: the 15-vector error [dphi, dv, dp, dba, dbg] (rotation error on the right, dR_true =
// dR Exp(dphi)) is propagated as Sigma <- F Sigma F^T + G Q G^T (Forster Eq. 62-63, extended by the bias
// random walk as GTSAM's PreintegratedCombinedMeasurements): the bias block grows as the random walk over
// the interval and couples into the increments through the bias Jacobians' increments. The white-noise
// densities are continuous [unit/sqrt(Hz)]; a sample of length dt has discrete variance sigma^2 / dt.
// Internally the rotation error is held on the left (dR_true = Exp(dR dphi) dR, the same covariance in
// the coordinates T = diag(dR, I, I, I, I)), where F's rotation block is the identity and its couplings
// are cross products; covariance() maps it back (Sigma = T^-1 Sigma_left T^-T), equal to rounding.
//
// Invariants (tests/core/estimation/imu_preintegration_test.cpp): noise-free increments of constant yaw
// rate, constant acceleration and a constant-twist circle match closed form; bias Jacobians match
// re-integration; Sigma matches a Monte Carlo estimate.
//
// References: [1] C. Forster, L. Carlone, F. Dellaert, D. Scaramuzza, "On-Manifold Preintegration for
// Real-Time Visual-Inertial Odometry", IEEE T-RO 2016.

#include <vector>

#include <Eigen/Core>

#include "core/estimation/estimator_params.hpp"
#include "core/estimation/imu_covariance_step.hpp"

namespace plumbline::estimation {

using Vector6 = Eigen::Matrix<double, 6, 1>;
using Matrix15 = Eigen::Matrix<double, 15, 15>;
using Matrix9 = Eigen::Matrix<double, 9, 9>;

/// IMU biases in I: accelerometer [m/s^2] then gyroscope [rad/s], the order of the state's bias block.
struct ImuBias {
  Eigen::Vector3d accel = Eigen::Vector3d::Zero();
  Eigen::Vector3d gyro = Eigen::Vector3d::Zero();
  Vector6 vector() const {
    Vector6 v;
    v << accel, gyro;
    return v;
  }
  static ImuBias from_vector(const Vector6& v) { return ImuBias{v.head<3>(), v.tail<3>()}; }
};

/// N(phi) = int_0^1 (1 - s) Exp(s phi) ds = I/2 + (theta - sin theta)/theta^3 hat(phi)
///          + (theta^2/2 - 1 + cos theta)/theta^4 hat(phi)^2: the double integral of a steady rotation.
Eigen::Matrix3d double_integral_so3(const Eigen::Vector3d& phi);

class ImuPreintegration {
 public:
  ImuPreintegration() { reset_state(); }
  ImuPreintegration(const ImuNoiseParams& noise, const ImuBias& bias_bar)
      : noise_(noise), bias_bar_(bias_bar) {
    reset_state();
  }

  /// Adds one piecewise-constant sample held for dt [s] > 0 (specific force [m/s^2], rate [rad/s], in I).
  void integrate(const Eigen::Vector3d& accel_I, const Eigen::Vector3d& gyro_I, double dt);

  /// Re-integrates the stored samples with a new linearization bias (resets Jacobians and covariance).
  void reintegrate(const ImuBias& bias_bar);

  /// Appends every sample of `next` (same noise; its own linearization bias is ignored): the increments
  /// then span both intervals, used when a node between the two is removed.
  void append(const ImuPreintegration& next);

  double dt() const { return dt_; }
  const Eigen::Matrix3d& delta_R() const { return dR_; }
  const Eigen::Vector3d& delta_v() const { return dv_; }
  const Eigen::Vector3d& delta_p() const { return dp_; }
  const ImuBias& bias_bar() const { return bias_bar_; }
  /// The 15 x 15 covariance of [dphi, dv, dp, dba, dbg] (rotation error on the right), exactly symmetric.
  Matrix15 covariance() const;
  const ImuNoiseParams& noise() const { return noise_; }
  bool empty() const { return samples_.empty(); }
  int num_samples() const { return static_cast<int>(samples_.size()); }

  /// dR^T (dR dR_dbg): the Jacobian is held on the left, where its recursion is a sum.
  Eigen::Matrix3d dR_dbg() const { return dR_.transpose() * dR_dbg_left_; }
  const Eigen::Matrix3d& dv_dba() const { return dv_dba_; }
  const Eigen::Matrix3d& dv_dbg() const { return dv_dbg_; }
  const Eigen::Matrix3d& dp_dba() const { return dp_dba_; }
  const Eigen::Matrix3d& dp_dbg() const { return dp_dbg_; }

  /// The increments corrected to first order for `bias` (Forster Eq. 44).
  Eigen::Matrix3d corrected_delta_R(const ImuBias& bias) const;
  Eigen::Vector3d corrected_delta_v(const ImuBias& bias) const;
  Eigen::Vector3d corrected_delta_p(const ImuBias& bias) const;

 private:
  struct Sample {
    Eigen::Vector3d accel;
    Eigen::Vector3d gyro;
    double dt;
  };
  void propagate(const Sample& s);

  ImuNoiseParams noise_;
  ImuBias bias_bar_;
  std::vector<Sample> samples_;
  double dt_ = 0.0;
  Eigen::Matrix3d dR_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d dv_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d dp_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d dv_dba_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dv_dbg_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dp_dba_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dp_dbg_ = Eigen::Matrix3d::Zero();
  Eigen::Matrix3d dR_dbg_left_ = Eigen::Matrix3d::Zero();  // dR dR_dbg: the rotation Jacobian on the left
  // The covariance with the rotation error on the left: S_ the increments' 9 x 9 block (rotation, velocity,
  // position; both triangles), X_ their cross covariance with [accelerometer, gyroscope] bias; the bias
  // blocks are var_ba_ I and var_bg_ I and uncorrelated exactly. Both padded to kImuCovarianceStride rows
  // (the rest zero) so their columns are whole packets (imu_covariance_step.hpp).
  using MatrixS = Eigen::Matrix<double, kImuCovarianceStride, 9>;
  using MatrixX = Eigen::Matrix<double, kImuCovarianceStride, 6>;
  MatrixS S_;
  MatrixX X_;
  double var_ba_ = 0.0;
  double var_bg_ = 0.0;
  void reset_state();  // the empty interval: identity increments, zero Jacobians and covariance
};

}  // namespace plumbline::estimation
