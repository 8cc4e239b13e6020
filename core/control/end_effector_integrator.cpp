#include "core/control/end_effector_integrator.hpp"

#include <algorithm>
#include <cmath>

namespace plumbline::control {
namespace {

Eigen::Vector2d clip_norm(const Eigen::Vector2d& v, double limit) {
  const double n = v.norm();
  return n > limit ? Eigen::Vector2d(v * (limit / n)) : v;
}

double clip(double x, double limit) { return std::clamp(x, -limit, limit); }

}  // namespace

EndEffectorIntegrator::EndEffectorIntegrator(const EndEffectorLimits& limits, const OmniWheelGeometry& wheels)
    : limits_(limits), wheels_(wheels), kinematics_(wheels) {}

EndEffectorIntegrator::Output EndEffectorIntegrator::step(const Eigen::Vector3d& accel_B, bool degenerate,
                                                          const Eigen::Matrix3d& R_BT, double dt) {
  if (dt > 0.0) {
    Eigen::Vector2d a;
    double alpha;
    if (degenerate) {
      a = clip_norm(-velocity_B_.head<2>() / dt, limits_.max_accel);
      alpha = clip(-velocity_B_.z() / dt, limits_.max_accel / wheels_.mount_radius);
    } else {
      a = clip_norm(accel_B.head<2>(), limits_.max_accel);
      alpha = clip(accel_B.z(), limits_.max_accel / wheels_.mount_radius);
    }
    velocity_B_.head<2>() = clip_norm(velocity_B_.head<2>() + a * dt, limits_.max_speed);
    velocity_B_.z() = clip(velocity_B_.z() + alpha * dt, limits_.max_yaw_rate);
  }
  Output out;
  // v_T = (R_BT^T (v_x, v_y, 0)).xy and w_T = (R_BT^T (0, 0, w_z)).z, written out without the zero terms.
  const double v_x = velocity_B_.x();
  const double v_y = velocity_B_.y();
  out.twist_T = Eigen::Vector3d(R_BT(0, 0) * v_x + R_BT(1, 0) * v_y, R_BT(0, 1) * v_x + R_BT(1, 1) * v_y,
                                R_BT(2, 2) * velocity_B_.z());
  out.omega = kinematics_.inverse(out.twist_T);
  const double fastest = out.omega.cwiseAbs().maxCoeff();
  if (fastest > wheels_.max_wheel_speed) {
    const double scale = wheels_.max_wheel_speed / fastest;
    out.omega *= scale;
    out.twist_T *= scale;
    velocity_B_ *= scale;
    out.wheel_limited = true;
  }
  return out;
}

}  // namespace plumbline::control
