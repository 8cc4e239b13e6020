#include "core/control/navigation_cycle.hpp"

#include <algorithm>

#include "core/rmp/policies.hpp"
#include "core/rmp/rmp.hpp"

namespace plumbline::control {
namespace {

using rmp::PolicyId;

}  // namespace

NavigationCycle::NavigationCycle(const NavigationParams& params, const geometry::RobotExtrinsics& extrinsics)
    : params_(params),
      extrinsics_(extrinsics),
      base_(params.base),
      end_effector_(params.end_effector, params.wheels) {}

const NavigationOutput& NavigationCycle::step(const NavigationInputs& in) {
  TimeNs period = params_.nominal_period_ns;
  if (has_last_) {
    period = std::clamp<TimeNs>(in.t_ns - last_t_ns_, 0, params_.max_period_ns);
  }
  const double dt = to_seconds(period);
  last_t_ns_ = in.t_ns;
  has_last_ = true;
  if (!base_.initialized()) {
    base_.reset(in.X_OI, in.v_OI_O, in.w_OI_I);
  }

  rmp::PolicyInputs p;
  p.X_OI = in.X_OI;
  p.v_OI_O = base_.reference().v_OI_O;
  p.w_OI_I = in.X_OI.rotation().transpose() * base_.angular_velocity_O();
  p.X_BO = in.X_BO;
  p.X_ST = in.X_ST;
  p.has_tool_pose = in.has_tool_pose;
  p.depth = in.depth;
  p.has_depth = in.has_depth;
  p.p_BT_target = in.p_BT_target;
  p.p_B_station = in.p_B_station;
  p.v_ee_B = end_effector_.velocity_B().head<2>();
  p.spring_tare = in.spring_tare;

  const rmp::PolicyParams& pp = params_.policies;
  std::array<rmp::PolicyValue, rmp::kPolicyCount> values;
  values[rmp::index_of(PolicyId::kEeNavigation)] = rmp::ee_navigation(p, extrinsics_, pp.ee_navigation);
  values[rmp::index_of(PolicyId::kSpringLoading)] = rmp::spring_loading(p, extrinsics_, pp.spring_loading);
  values[rmp::index_of(PolicyId::kDepthServoing)] = rmp::depth_servoing(p, pp.depth_servoing);
  values[rmp::index_of(PolicyId::kEeFollowing)] = rmp::ee_following(p, extrinsics_, pp.ee_following);
  values[rmp::index_of(PolicyId::kPrismTracking)] = rmp::prism_tracking(p, extrinsics_, pp.prism_tracking);

  // Every base Jacobian is blockdiag(R_XO, R_XO), so the 6-D sum splits exactly into a linear and an
  // angular 3-D one (the summed metric is block-diagonal): two 3x3 solves instead of one 6x6.
  NavigationTelemetry& tm = output_.telemetry;
  rmp::RmpAccumulator<3> linear_sum;
  rmp::RmpAccumulator<3> angular_sum;
  rmp::RmpAccumulator<3> ee_sum;
  for (int i = 0; i < rmp::kPolicyCount; ++i) {
    const auto k = static_cast<std::size_t>(i);
    rmp::PolicyValue& v = values[k];
    const bool enabled = in.enabled[k] && !forced_off_[k];
    v.task.metric *= enabled ? 1.0 : 0.0;
    tm.policies[k] = {enabled, v.valid, v.task.metric, v.task.f};
    if (i == rmp::index_of(PolicyId::kEeNavigation)) {
      ee_sum.add<6>(v.task, rmp::end_effector_jacobian());
    } else {
      linear_sum.add<3>(rmp::DiagonalRmp<3>{v.task.f.head<3>(), v.task.metric.head<3>()}, v.R_XC);
      angular_sum.add<3>(rmp::DiagonalRmp<3>{v.task.f.tail<3>(), v.task.metric.tail<3>()}, v.R_XC);
    }
  }
  if (in.has_base_goal) {
    // The goal attractor acts in O itself: its Jacobian is the identity.
    const BaseGoalParams& g = params_.base_goal;
    const Eigen::Vector3d error = in.p_OI_goal - in.X_OI.translation();
    rmp::DiagonalRmp<3> goal;
    goal.f = rmp::attractor_accel<3>(error, base_.reference().v_OI_O, g.attractor);
    goal.metric = Eigen::Vector3d(g.weight, g.weight, in.base_goal_z ? g.weight : 0.0);
    linear_sum.add<3>(goal, Eigen::Matrix3d::Identity());
    tm.base_goal_accel_O = goal.f;
  } else {
    tm.base_goal_accel_O.setZero();
  }
  tm.base_goal_active = in.has_base_goal;
  const rmp::Resolution<3> linear = linear_sum.resolve(params_.resolve);
  const rmp::Resolution<3> angular = angular_sum.resolve(params_.resolve);
  const rmp::Resolution<3> ee = ee_sum.resolve(params_.resolve);
  Vector6 base_accel;
  base_accel << linear.accel, angular.accel;

  output_.base = base_.step(in.t_ns, base_accel, linear.degenerate, angular.degenerate, in.X_OI, in.v_OI_O,
                            in.w_OI_I, dt);

  // T's attitude in B; without a tool pose T is taken aligned with S (its rest attitude).
  Eigen::Matrix3d R_BT = (in.X_BO * in.X_OI * extrinsics_.X_IS).rotation();
  if (in.has_tool_pose) {
    R_BT = R_BT * in.X_ST.rotation();
  }
  const EndEffectorIntegrator::Output wheels = end_effector_.step(ee.accel, ee.degenerate, R_BT, dt);
  output_.wheels.t_ns = in.t_ns;
  for (int i = 0; i < 3; ++i) {
    output_.wheels.omega[static_cast<std::size_t>(i)] = wheels.omega(i);
  }

  tm.t_ns = in.t_ns;
  tm.dt = dt;
  tm.base_accel_O = base_accel;
  tm.ee_accel_B = ee.accel;
  tm.base_linear_degenerate = linear.degenerate;
  tm.base_angular_degenerate = angular.degenerate;
  tm.base_degenerate = linear.degenerate && angular.degenerate;
  tm.ee_degenerate = ee.degenerate;
  tm.base_degenerate_cycles += tm.base_degenerate ? 1 : 0;
  tm.ee_degenerate_cycles += ee.degenerate ? 1 : 0;
  tm.ee_velocity_B = end_effector_.velocity_B();
  tm.wheel_omega = wheels.omega;
  tm.wheel_limited = wheels.wheel_limited;
  return output_;
}

}  // namespace plumbline::control
