#include "drivers/sim/sensor_models.hpp"

#include <cmath>

#include "core/geometry/so3.hpp"

namespace plumbline::drivers::sim {
namespace {

const Eigen::Vector3d kGravity_B(0.0, 0.0, -9.81);

Eigen::Vector3d normal3(Random& r, double sigma) {
  const double x = r.normal(sigma);
  const double y = r.normal(sigma);
  const double z = r.normal(sigma);
  return Eigen::Vector3d(x, y, z);
}


}  // namespace

ImuModel::ImuModel(const ImuParams& params, Random random) : params_(params), random_(random) {
  b_a_ = normal3(random_, params_.accel_turn_on_bias);
  b_g_ = normal3(random_, params_.gyro_turn_on_bias);
}

ImuSample ImuModel::sample(TimeNs t, const Eigen::Matrix3d& R_BI, const Eigen::Vector3d& a_B,
                           const Eigen::Vector3d& w_I, double dt) {
  const double root_dt = std::sqrt(dt);
  b_a_ += normal3(random_, params_.accel_bias_random_walk * root_dt);
  b_g_ += normal3(random_, params_.gyro_bias_random_walk * root_dt);
  ImuSample s;
  s.t_ns = t;
  s.accel_I = R_BI.transpose() * (a_B - kGravity_B) + b_a_ + normal3(random_, params_.accel_noise_density / root_dt);
  s.gyro_I = w_I + b_g_ + normal3(random_, params_.gyro_noise_density / root_dt);
  return s;
}

VioModel::VioModel(const VioParams& params, bool frozen, Random random, const geometry::RigidTransform& X_BV0)
    : params_(params), frozen_(frozen), random_(random) {
  // The T265 starts its frame at its first pose, gravity aligned: keep the yaw, drop the tilt.
  const Eigen::Matrix3d& R = X_BV0.rotation();
  X_BO_ = geometry::RigidTransform(geometry::rotation_z(geometry::yaw_of(R)), X_BV0.translation());
}

void VioModel::advance(double dt, double distance) {
  if (frozen_) return;
  const double sigma_p = std::hypot(params_.drift_per_distance * distance, params_.drift_position_rw * std::sqrt(dt));
  Eigen::Vector3d dp = normal3(random_, sigma_p);
  const double dyaw = random_.normal(params_.drift_yaw_rw * std::sqrt(dt));
  if (params_.jump_rate > 0.0 && random_.bernoulli(params_.jump_rate * dt)) {
    dp += normal3(random_, params_.jump_sigma);
    ++jumps_;
  }
  // Drift of O seen from B: O moves and turns about its own origin.
  X_BO_ = geometry::RigidTransform(X_BO_.rotation() * geometry::rotation_z(dyaw), X_BO_.translation() + dp);
}

VioSample VioModel::sample(TimeNs t, const geometry::RigidTransform& X_BV) {
  VioSample s;
  s.t_ns = t;
  const geometry::RigidTransform X_OV = X_BO_.inverse() * X_BV;
  s.X_OV = geometry::RigidTransform(X_OV.rotation() * geometry::exp_so3(normal3(random_, params_.rotation_noise)),
                                    X_OV.translation() + normal3(random_, params_.position_noise));
  return s;
}

PrismModel::PrismModel(const PrismParams& params, const Eigen::Vector3d& p_B_station, Random random)
    : params_(params), station_(p_B_station), random_(random) {}

void PrismModel::update_lock(TimeNs t, const Eigen::Vector3d& p_BP, const Eigen::Vector3d& p_BI) {
  const Eigen::Vector3d line = p_BP - station_;
  const double length = line.norm();
  const Eigen::Vector3d u = line / length;
  const double along = (p_BI - station_).dot(u);
  const bool occluded =
      along > 0.0 && along < length && (p_BI - station_ - along * u).norm() < params_.occluder_radius;
  if (occluded) {
    locked_ = false;
    clear_since_ = -1;
    return;
  }
  if (!locked_) {
    if (clear_since_ < 0) clear_since_ = t;
    if (t - clear_since_ >= from_seconds(params_.reacquire_time)) locked_ = true;
  }
}

std::optional<PrismSample> PrismModel::sample(TimeNs t, const Eigen::Vector3d& p_BP) {
  if (!locked_) return std::nullopt;
  const Eigen::Vector3d line = p_BP - station_;
  const double range = line.norm();
  PrismSample s;
  s.t_ns = t;
  s.p_BP = p_BP + normal3(random_, params_.sigma + params_.beam_divergence * range);
  if (random_.bernoulli(params_.outlier_probability)) {
    s.p_BP += line / range * random_.uniform(0.005, params_.outlier_range_max);
    ++outliers_;
  }
  return s;
}

ToolPoseSample ToolCameraAnalytic::sample(TimeNs t, const geometry::RigidTransform& X_ST) {
  const Eigen::Vector3d rot(random_.normal(params_.tilt_sigma), random_.normal(params_.tilt_sigma),
                            random_.normal(params_.yaw_sigma));
  ToolPoseSample s;
  s.t_ns = t;
  s.X_ST = geometry::RigidTransform(X_ST.rotation() * geometry::exp_so3(rot),
                                    X_ST.translation() + normal3(random_, params_.position_sigma));
  return s;
}

std::optional<double> DepthModel::true_range(const geometry::RigidTransform& X_BI, const CeilingSurface& ceiling) {
  const Eigen::Vector3d e = X_BI.rotation().col(2);
  if (e.z() < 0.5) return std::nullopt;
  const Eigen::Vector3d& p = X_BI.translation();
  double s = (ceiling.height(p.x(), p.y()) - p.z()) / e.z();
  // One fixed-point refinement on the uneven surface (slopes are small).
  const Eigen::Vector3d hit = p + s * e;
  s = (ceiling.height(hit.x(), hit.y()) - p.z()) / e.z();
  if (s <= 0.0) return std::nullopt;
  return s;
}

std::optional<DepthSample> DepthModel::sample(TimeNs t, const geometry::RigidTransform& X_BI,
                                              const CeilingSurface& ceiling) {
  const std::optional<double> range = true_range(X_BI, ceiling);
  if (!range || *range < params_.min_range || *range > params_.max_range) return std::nullopt;
  DepthSample s;
  s.t_ns = t;
  s.distance = *range + random_.normal(params_.sigma + params_.sigma_per_range * *range);
  return s;
}

}  // namespace plumbline::drivers::sim
