// The 200 Hz navigation cycle end to end: enabling and forcing off, the pen tip driven to its target
// through the wheels, the base through its reference, the telemetry record, and no allocation per cycle.
#include "core/control/navigation_cycle.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>
#include <vector>

#include "core/geometry/so3.hpp"

// Counting global allocations, to show the cycle allocates nothing.
namespace {
std::atomic<long> g_allocations{0};
}  // namespace
void* operator new(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(size == 0 ? 1 : size)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace plumbline::control {
namespace {

using geometry::RigidTransform;
using rmp::PolicyId;
constexpr TimeNs kPeriod = 5 * kNsPerMillisecond;

// The default scenario: base under the ceiling near home, in contact with 10 mm compression.
NavigationInputs in_contact() {
  NavigationInputs in;
  in.X_OI = RigidTransform(geometry::exp_so3(Eigen::Vector3d(0.0, 0.0, 0.4)), Eigen::Vector3d(2.0, 2.0, 2.71));
  in.X_BO = RigidTransform(geometry::exp_so3(Eigen::Vector3d(0.0, 0.0, -0.3)), Eigen::Vector3d(0.1, 0.05, 0.0));
  in.X_ST = RigidTransform(Eigen::Vector3d(0.0, 0.0, 0.110));
  in.has_tool_pose = true;
  in.depth = 0.29;
  in.has_depth = true;
  in.p_B_station = Eigen::Vector3d(1.0, 1.0, 1.6);
  in.p_BT_target = (in.X_BO * in.X_OI * geometry::RobotExtrinsics{}.X_IS * in.X_ST).translation();
  return in;
}

TEST(NavigationCycle, WithEveryPolicyOffItCommandsNothing) {
  NavigationCycle cycle(NavigationParams{}, geometry::RobotExtrinsics{});
  NavigationInputs in = in_contact();
  in.p_BT_target += Eigen::Vector3d(0.02, 0.0, 0.0);
  for (int i = 0; i < 10; ++i) {
    in.t_ns = i * kPeriod;
    const NavigationOutput& out = cycle.step(in);
    EXPECT_TRUE(out.base.X_OI.is_nearly_equal_to(in.X_OI, 1e-15));
    EXPECT_EQ(out.base.v_OI_O.norm(), 0.0);
    EXPECT_EQ(out.wheels.omega, (std::array<double, 3>{0.0, 0.0, 0.0}));
  }
  const NavigationTelemetry& tm = cycle.last().telemetry;
  EXPECT_TRUE(tm.base_degenerate);
  EXPECT_TRUE(tm.ee_degenerate);
  EXPECT_EQ(tm.base_degenerate_cycles, 10u);
  EXPECT_EQ(tm.ee_degenerate_cycles, 10u);
  for (const PolicyTelemetry& p : tm.policies) {
    EXPECT_FALSE(p.enabled);
    EXPECT_TRUE(p.valid);
    EXPECT_EQ(p.metric, Vector6::Zero());
  }
  // The disabled end-effector policy still reports what it would do.
  EXPECT_GT(tm.policies[rmp::index_of(PolicyId::kEeNavigation)].accel.head<2>().norm(), 0.0);
}

TEST(NavigationCycle, TheWheelsDriveThePenTipToTheTargetInB) {
  NavigationCycle cycle(NavigationParams{}, geometry::RobotExtrinsics{});
  NavigationInputs in = in_contact();
  in.enabled[rmp::index_of(PolicyId::kEeNavigation)] = true;
  const RigidTransform X_BS = in.X_BO * in.X_OI * geometry::RobotExtrinsics{}.X_IS;
  // The tool yawed 0.3 rad in S, starting 38.7 mm from the target (paper E2).
  const Eigen::Matrix3d R_ST = geometry::exp_so3(Eigen::Vector3d(0.0, 0.0, 0.3));
  Eigen::Vector3d p_BT = in.p_BT_target + Eigen::Vector3d(-0.03, 0.0245, 0.0);
  const OmniWheelKinematics wheels(NavigationParams{}.wheels);
  double converged_at = -1.0;
  for (int i = 0; i < 1600; ++i) {
    in.t_ns = i * kPeriod;
    in.X_ST = RigidTransform(R_ST, X_BS.inverse() * p_BT);
    const NavigationOutput& out = cycle.step(in);
    // The platform moves as its wheels say (no slip): twist in T, rotated into B.
    const Eigen::Vector3d omega(out.wheels.omega[0], out.wheels.omega[1], out.wheels.omega[2]);
    const Eigen::Vector3d twist_T = wheels.forward(omega);
    const Eigen::Vector3d v_B = X_BS.rotation() * R_ST * Eigen::Vector3d(twist_T.x(), twist_T.y(), 0.0);
    p_BT += v_B * to_seconds(kPeriod);
    if (converged_at < 0 && (p_BT - in.p_BT_target).head<2>().norm() < 1e-3) converged_at = i * 0.005;
  }
  EXPECT_GT(converged_at, 0.0);
  EXPECT_LT(converged_at, 4.0);
  EXPECT_LT((p_BT - in.p_BT_target).head<2>().norm(), 1e-5);
  EXPECT_TRUE(cycle.last().telemetry.base_degenerate);  // the base is left alone
}

TEST(NavigationCycle, AnOperatorForceOffOverridesTheMask) {
  NavigationCycle cycle(NavigationParams{}, geometry::RobotExtrinsics{});
  NavigationInputs in = in_contact();
  in.p_BT_target += Eigen::Vector3d(0.02, 0.0, 0.0);
  in.enabled = rmp::kAllPoliciesOn;
  cycle.set_forced_off(PolicyId::kEeNavigation, true);
  const NavigationOutput& out = cycle.step(in);
  const PolicyTelemetry& ee = out.telemetry.policies[rmp::index_of(PolicyId::kEeNavigation)];
  EXPECT_FALSE(ee.enabled);
  EXPECT_EQ(ee.metric, Vector6::Zero());
  EXPECT_EQ(out.wheels.omega, (std::array<double, 3>{0.0, 0.0, 0.0}));
  cycle.set_forced_off(PolicyId::kEeNavigation, false);
  in.t_ns += kPeriod;
  EXPECT_GT(std::abs(cycle.step(in).wheels.omega[1]), 0.0);
}

TEST(NavigationCycle, TelemetryCarriesEachPolicyAndTheResolvedCommands) {
  NavigationCycle cycle(NavigationParams{}, geometry::RobotExtrinsics{});
  NavigationInputs in = in_contact();
  in.p_BT_target += Eigen::Vector3d(0.01, -0.01, 0.0);
  in.enabled = rmp::kAllPoliciesOn;
  const NavigationOutput& out = cycle.step(in);
  const NavigationTelemetry& tm = out.telemetry;
  const std::array<std::array<int, 6>, rmp::kPolicyCount> masks = {{{1, 1, 0, 0, 0, 0},
                                                                    {0, 0, 1, 0, 0, 0},
                                                                    {0, 0, 1, 0, 0, 0},
                                                                    {1, 1, 0, 0, 0, 0},
                                                                    {0, 0, 0, 0, 0, 1}}};
  for (int i = 0; i < rmp::kPolicyCount; ++i) {
    const PolicyTelemetry& p = tm.policies[static_cast<std::size_t>(i)];
    EXPECT_TRUE(p.enabled && p.valid) << rmp::kPolicyNames[static_cast<std::size_t>(i)];
    for (int k = 0; k < 6; ++k) {
      EXPECT_EQ(p.metric(k) > 0.0, masks[static_cast<std::size_t>(i)][static_cast<std::size_t>(k)] == 1)
          << rmp::kPolicyNames[static_cast<std::size_t>(i)] << " axis " << k;
    }
  }
  EXPECT_FALSE(tm.base_degenerate);
  EXPECT_FALSE(tm.ee_degenerate);
  EXPECT_LT((out.base.a_OI_O - tm.base_accel_O.head<3>()).norm(), 1e-15);  // within the limits: unclipped
  EXPECT_EQ(tm.base_accel_O(3), 0.0);  // no roll or pitch metric: the minimum-norm solution leaves them
  EXPECT_EQ(tm.base_accel_O(4), 0.0);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(tm.wheel_omega(k), out.wheels.omega[static_cast<std::size_t>(k)]);
  EXPECT_EQ(out.base.t_ns, in.t_ns);
  EXPECT_EQ(out.wheels.t_ns, in.t_ns);
  // The reference carries the estimate it was computed against: the flight controller's feedback.
  const bool same_estimate = out.base.feedback.X_OI.translation() == in.X_OI.translation() &&
                             out.base.feedback.X_OI.rotation() == in.X_OI.rotation() &&
                             out.base.feedback.v_OI_O == in.v_OI_O;
  EXPECT_TRUE(out.base.feedback.valid && same_estimate);
}

TEST(NavigationCycle, DepthServoingBringsABaseThatTracksItsReferenceToTheCeiling) {
  const NavigationParams params;
  NavigationCycle cycle(params, geometry::RobotExtrinsics{});
  NavigationInputs in = in_contact();
  in.has_tool_pose = false;
  in.enabled[rmp::index_of(PolicyId::kDepthServoing)] = true;
  const double ceiling = 3.0;
  in.X_OI.set_translation(Eigen::Vector3d(2.0, 2.0, 2.0));
  for (int i = 0; i < 3000; ++i) {
    in.t_ns = i * kPeriod;
    in.depth = ceiling - in.X_OI.translation().z();
    const NavigationOutput& out = cycle.step(in);
    in.X_OI = out.base.X_OI;  // a perfectly tracking impedance controller
    in.v_OI_O = out.base.v_OI_O;
    in.w_OI_I = out.base.w_OI_I;
  }
  const double distance = ceiling - in.X_OI.translation().z() - params.policies.depth_servoing.platform_offset;
  EXPECT_NEAR(distance, params.policies.depth_servoing.contact_distance, 1e-4);
}

TEST(NavigationCycle, TheBaseGoalFliesTheBaseThereAndStops) {
  const NavigationParams params;
  NavigationCycle cycle(params, geometry::RobotExtrinsics{});
  NavigationInputs in = in_contact();
  in.has_tool_pose = false;
  in.X_OI = RigidTransform(Eigen::Vector3d(2.0, 2.0, 0.0));
  in.has_base_goal = true;
  in.p_OI_goal = Eigen::Vector3d(5.0, 3.0, 2.2);
  double max_speed = 0.0;
  double max_overshoot = 0.0;
  for (int i = 0; i < 4000; ++i) {  // 20 s
    in.t_ns = i * kPeriod;
    const NavigationOutput& out = cycle.step(in);
    in.X_OI = out.base.X_OI;  // a perfectly tracking impedance controller
    in.v_OI_O = out.base.v_OI_O;
    max_speed = std::max(max_speed, in.v_OI_O.norm());
    max_overshoot = std::max(max_overshoot, in.X_OI.translation().x() - in.p_OI_goal.x());
  }
  EXPECT_LT((in.X_OI.translation() - in.p_OI_goal).norm(), 0.005);
  EXPECT_LT(in.v_OI_O.norm(), 0.01);
  EXPECT_LE(max_speed, params.base.max_linear_velocity + 1e-9);
  EXPECT_LT(max_overshoot, 0.02);
  EXPECT_TRUE(cycle.last().telemetry.base_goal_active);
}

TEST(NavigationCycle, WithoutZTheBaseGoalLeavesHeightToDepthServoing) {
  const NavigationParams params;
  NavigationCycle cycle(params, geometry::RobotExtrinsics{});
  NavigationInputs in = in_contact();
  in.has_tool_pose = false;
  in.enabled[rmp::index_of(PolicyId::kDepthServoing)] = true;
  in.X_OI = RigidTransform(Eigen::Vector3d(2.05, 2.0, 2.2));
  in.has_base_goal = true;
  in.p_OI_goal = Eigen::Vector3d(2.0, 2.0, 2.2);  // z would hold 2.2 m if it counted
  in.base_goal_z = false;
  for (int i = 0; i < 3000; ++i) {
    in.t_ns = i * kPeriod;
    in.depth = 3.0 - in.X_OI.translation().z();
    const NavigationOutput& out = cycle.step(in);
    in.X_OI = out.base.X_OI;
    in.v_OI_O = out.base.v_OI_O;
  }
  EXPECT_NEAR(in.X_OI.translation().x(), 2.0, 0.005);
  const double distance = 3.0 - in.X_OI.translation().z() - params.policies.depth_servoing.platform_offset;
  EXPECT_NEAR(distance, params.policies.depth_servoing.contact_distance, 1e-3);
}

TEST(NavigationCycle, ACycleDoesNotAllocate) {
  NavigationCycle cycle(NavigationParams{}, geometry::RobotExtrinsics{});
  NavigationInputs in = in_contact();
  in.enabled = rmp::kAllPoliciesOn;
  in.p_BT_target += Eigen::Vector3d(0.01, 0.02, 0.0);
  {
    const long probe = g_allocations.load();
    const std::vector<int> v(10);  // the counter sees allocations
    EXPECT_EQ(g_allocations.load() - probe, 1) << v.size();
  }
  const long before = g_allocations.load();
  for (int i = 0; i < 1000; ++i) {
    in.t_ns = i * kPeriod;
    cycle.step(in);
  }
  EXPECT_EQ(g_allocations.load() - before, 0);
}

}  // namespace
}  // namespace plumbline::control
