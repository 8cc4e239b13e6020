#include "service/runtime/estimator_state_source.hpp"

#include <algorithm>
#include <cmath>

#include "core/geometry/so3.hpp"

namespace plumbline::runtime {

EstimatorStateSource::EstimatorStateSource(const estimation::EstimatorParams& params,
                                           const geometry::RobotExtrinsics& extrinsics, EstimatorSourceParams limits)
    : estimator_(params, extrinsics), limits_(limits), p_IP_(extrinsics.p_IP) {}

void EstimatorStateSource::add(const drivers::SensorBatch& batch) {
  // IMU first, so the VIO and prism stamps of the same batch are covered by IMU; the local smoother
  // inserts late samples inside its window.
  for (const ImuSample& s : batch.imu) {
    estimator_.add_imu(s);
    last_gyro_ = s.gyro_I;
    newest_imu_ = std::max(newest_imu_, s.t_ns);
  }
  for (const VioSample& s : batch.vio) estimator_.add_vio(s);
  for (const PrismSample& s : batch.prism) {
    estimator_.add_prism(s);
    if (!first_prism_ && estimator_.initialized()) {
      first_prism_ = s;
      first_prism_X_OI_ = estimator_.latest().X_OI;
    }
  }
  if (newest_imu_ >= 0) estimator_.step(newest_imu_);
}

StateEstimate EstimatorStateSource::estimate(TimeNs, const geometry::RigidTransform& X_ST) {
  StateEstimate s;
  s.initialized = estimator_.initialized() && estimator_.X_BO().has_value();
  if (!estimator_.initialized()) {
    s.healthy = false;
    s.problem = "not initialized";
    s.sigma_p_BT_xy = s.sigma_yaw_BO = M_PI;
    return s;
  }
  const estimation::NavState nav = estimator_.latest();
  s.X_OI = nav.X_OI;
  s.v_OI_O = nav.v_OI_O;
  s.w_OI_I = last_gyro_ - nav.bias.gyro;
  if (const auto X_BO = estimator_.X_BO(); X_BO && s.initialized) {
    s.X_BO = *X_BO;
  } else if (first_prism_) {
    // Until the global graph aligns O with B: the guessed yaw, and the translation that puts the prism
    // where the total station saw it first (good to the lever arm times the yaw error; takeoff is flown
    // in O and needs no more).
    Eigen::Matrix3d R_BO = X_BO_guess_.rotation();
    if (heading_guess_) {
      const Eigen::Matrix3d& R_OI = first_prism_X_OI_.rotation();
      R_BO = geometry::rotation_z(*heading_guess_ - geometry::yaw_of(R_OI));
    }
    const Eigen::Vector3d p_OP = first_prism_X_OI_.translation() + first_prism_X_OI_.rotation() * p_IP_;
    s.X_BO = geometry::RigidTransform(R_BO, first_prism_->p_BP - R_BO * p_OP);
  }
  s.sigma_yaw_BO = estimator_.sigma_yaw_BO();
  s.sigma_p_BT_xy = estimator_.sigma_p_BT(X_ST);
  s.cov_p_BT_xy = Eigen::Matrix2d::Identity() * s.sigma_p_BT_xy * s.sigma_p_BT_xy;
  if (!have_origin_) {
    origin_ = nav.X_OI.translation();
    have_origin_ = true;
  }
  if (!nav.X_OI.translation().allFinite() || !nav.v_OI_O.allFinite()) {
    s.problem = "not finite";
  } else if (!(nav.v_OI_O.norm() < limits_.max_speed)) {
    s.problem = "diverged: speed beyond the limit";
  } else if (!((nav.X_OI.translation() - origin_).norm() < limits_.max_excursion)) {
    s.problem = "diverged: position beyond the excursion limit";
  }
  s.healthy = s.problem == nullptr;
  return s;
}

}  // namespace plumbline::runtime
