#include "core/estimation/nav_state.hpp"

#include "core/geometry/so3.hpp"

namespace plumbline::estimation {

bool is_finite(const NavState& x) {
  return x.X_OI.translation().allFinite() && x.X_OI.rotation().allFinite() && x.v_OI_O.allFinite() &&
         x.bias.accel.allFinite() && x.bias.gyro.allFinite();
}

NavState propagate(const NavState& state, const Eigen::Vector3d& accel_I, const Eigen::Vector3d& gyro_I,
                   double dt, double gravity) {
  const Eigen::Vector3d g_O(0.0, 0.0, -gravity);
  const Eigen::Vector3d a = accel_I - state.bias.accel;
  const Eigen::Vector3d phi = (gyro_I - state.bias.gyro) * dt;
  const Eigen::Matrix3d& R = state.X_OI.rotation();
  NavState out = state;
  out.t_ns = state.t_ns + from_seconds(dt);
  const Eigen::Matrix3d R_next = R * geometry::exp_so3(phi);
  out.X_OI = geometry::RigidTransform(Eigen::Quaterniond(R_next),
                                      state.X_OI.translation() + state.v_OI_O * dt + 0.5 * g_O * dt * dt +
                                          R * (double_integral_so3(phi) * a) * (dt * dt));
  out.v_OI_O = state.v_OI_O + g_O * dt + R * (geometry::left_jacobian_so3(phi) * a) * dt;
  return out;
}

NavState predict(const NavState& state, const ImuPreintegration& pre, double gravity) {
  const Eigen::Vector3d g_O(0.0, 0.0, -gravity);
  const double dt = pre.dt();
  const Eigen::Matrix3d& R = state.X_OI.rotation();
  const Eigen::Vector3d& p = state.X_OI.translation();
  NavState out = state;
  out.t_ns = state.t_ns + from_seconds(dt);
  out.X_OI = geometry::RigidTransform(geometry::normalize_rotation(R * pre.corrected_delta_R(state.bias)),
                                      p + state.v_OI_O * dt + 0.5 * g_O * dt * dt +
                                          R * pre.corrected_delta_p(state.bias));
  out.v_OI_O = state.v_OI_O + g_O * dt + R * pre.corrected_delta_v(state.bias);
  return out;
}

}  // namespace plumbline::estimation
