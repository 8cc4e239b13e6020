#include "core/control/navigation_cycle.hpp"

#include <algorithm>

#include "core/rmp/rmp.hpp"

namespace plumbline::control {
namespace {

using rmp::PolicyId;

}  // namespace

NavigationCycle::NavigationCycle(const NavigationParams& params, const geometry::RobotExtrinsics& extrinsics)
    : params_(params),
      extrinsics_(extrinsics),
      policies_(params.policies, extrinsics),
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

  rmp::PolicyInputs& p = policy_inputs_;
  p.X_OI = in.X_OI;
  p.v_OI_O = base_.reference().v_OI_O;
  p.w_OI_I = in.X_OI.rotation().transpose() * base_.angular_velocity_O();
  p.X_BO = in.X_BO;
  p.X_ST = in.X_ST;
  p.has_tool_pose = in.has_tool_pose;
  p.depth = in.depth;
  p.has_depth = in.has_depth;
  p.p_BT_target = in.p_BT_target;
  p.v_BT_target = in.v_BT_target;
  p.a_BT_target = in.a_BT_target;
  p.p_B_station = in.p_B_station;
  p.v_ee_B = end_effector_.velocity_B().head<2>();
  p.spring_tare = in.spring_tare;

  std::array<rmp::PolicyValue, rmp::kPolicyCount>& values = values_;
  const rmp::PolicyFrames frames = policies_.evaluate(p, values);

  // Every base Jacobian is blockdiag(R_XO, R_XO), so the 6-D sum splits exactly into a linear and an
  // angular 3-D one (the summed metric is block-diagonal): two 3x3 solves instead of one 6x6. A policy
  // on O's own axes (R_XO = I) adds its diagonal; the others one Jacobian row per weighted axis.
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
    const rmp::Vector6& a = v.task.metric;
    const rmp::Vector6& f = v.task.f;
    if (i == rmp::index_of(PolicyId::kEeNavigation)) {
      // end_effector_jacobian(): task x, y, yaw are configuration axes 0, 1, 2; z, roll and pitch do
      // not reach the planar end-effector.
      if (a(0) != 0.0) ee_sum.add_axis(0, a(0), f(0));
      if (a(1) != 0.0) ee_sum.add_axis(1, a(1), f(1));
      if (a(5) != 0.0) ee_sum.add_axis(2, a(5), f(5));
    } else if (v.identity_jacobian) {
      linear_sum.add_diagonal(f.head<3>(), a.head<3>());
      angular_sum.add_diagonal(f.tail<3>(), a.tail<3>());
    } else {
      for (int r = 0; r < 3; ++r) {
        if (a(r) != 0.0) linear_sum.add_row(a(r), f(r), v.R_XC.row(r).transpose());
        if (a(3 + r) != 0.0) angular_sum.add_row(a(3 + r), f(3 + r), v.R_XC.row(r).transpose());
      }
    }
  }
  if (in.has_base_goal) {
    // The goal attractor acts in O itself: its Jacobian is the identity.
    const BaseGoalParams& g = params_.base_goal;
    const Eigen::Vector3d error = in.p_OI_goal - in.X_OI.translation();
    const Eigen::Vector3d goal_f =
        rmp::attractor_accel<3>(error, base_.reference().v_OI_O - in.v_OI_goal, g.attractor) + in.a_OI_goal;
    linear_sum.add_diagonal(goal_f, Eigen::Vector3d(g.weight, g.weight, in.base_goal_z ? g.weight : 0.0));
    tm.base_goal_accel_O = goal_f;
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
  output_.base.feedback = {true, in.X_OI, in.v_OI_O};

  // T's attitude in B; without a tool pose T is taken aligned with S (its rest attitude). R_BS = R_BO R_OS,
  // which is X_BI's rotation when R_IS is the identity (R_OS = R_OI).
  Eigen::Matrix3d R_BT = policies_.tool_camera_aligned() ? frames.X_BI.rotation()
                                                         : Eigen::Matrix3d(in.X_BO.rotation() * frames.R_OS);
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
