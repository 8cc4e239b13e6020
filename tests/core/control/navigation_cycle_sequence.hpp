#pragma once
// A fixed, seeded sequence of navigation cycles and the outputs it records, for the regression test
// (navigation_cycle_regression_test.cpp) that holds the cycle's results equal to those recorded from an
// earlier implementation while the cycle is made faster.
//
// Three configurations: the defaults (level reference, tool camera aligned with I); a tilted tool camera
// (R_IS not the identity) with a free-attitude reference (exp_so3 integration); and the defaults with a
// tight rotation lead, wheel and speed limits so the limits act. Each runs kCycles cycles with a state
// that carries over (the estimate follows the reference with noise) and random inputs every cycle:
// attitude and position, tool pose and depth present or missing, the station near or far (prism tracking's
// plane and fallback branches, and its invalid case), moving targets, random enable masks and operator
// force-offs, the base goal with and without z, time stamps with jitter and repeats.
//
// The random numbers come from std::mt19937_64 (fully specified by the standard) mapped by hand to
// [0, 1), so the sequence is the same with every standard library.

#include <Eigen/Core>
#include <cstdint>
#include <random>
#include <vector>

#include "core/control/navigation_cycle.hpp"
#include "core/geometry/so3.hpp"

namespace plumbline::control::testing {

inline constexpr int kSequenceConfigurations = 3;
inline constexpr int kSequenceCycles = 30;
/// Values recorded per cycle (see record_cycle).
inline constexpr int kValuesPerCycle = 45;

class SequenceRandom {
 public:
  explicit SequenceRandom(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1).
  double unit() { return static_cast<double>(engine_() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * unit(); }
  bool chance(double p) { return unit() < p; }
  Eigen::Vector3d vector(double half_width) {
    const double x = uniform(-half_width, half_width);
    const double y = uniform(-half_width, half_width);
    const double z = uniform(-half_width, half_width);
    return {x, y, z};
  }
  /// Uniform in the box [lo, hi] (components drawn in order x, y, z).
  Eigen::Vector3d box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    const double x = uniform(lo.x(), hi.x());
    const double y = uniform(lo.y(), hi.y());
    const double z = uniform(lo.z(), hi.z());
    return {x, y, z};
  }
  Eigen::Vector2d planar(double half_width) {
    const double x = uniform(-half_width, half_width);
    const double y = uniform(-half_width, half_width);
    return {x, y};
  }

 private:
  std::mt19937_64 engine_;
};

struct SequenceConfiguration {
  NavigationParams params;
  geometry::RobotExtrinsics extrinsics;
};

inline SequenceConfiguration sequence_configuration(int index) {
  SequenceConfiguration c;
  // The tuning the sequence was recorded with, where the defaults have been tuned since: the recording
  // guards the implementation, not the tuning.
  c.params.policies.ee_following.attractor = {0.2, 8.0, 0.020};
  if (index == 1) {
    c.extrinsics.X_IS = geometry::RigidTransform(geometry::exp_so3(Eigen::Vector3d(0.03, -0.02, 0.25)),
                                                 Eigen::Vector3d(0.01, -0.005, 0.06));
    c.extrinsics.p_IP = Eigen::Vector3d(0.02, 0.16, -0.11);
    c.params.base.level_attitude = false;
  } else if (index == 2) {
    c.params.base.max_angle_lead = 0.05;
    c.params.base.max_horizontal_lead = 0.01;
    c.params.base.max_linear_accel = 0.3;
    c.params.end_effector.max_speed = 0.02;
    c.params.wheels.max_wheel_speed = 0.05;
  }
  return c;
}

/// The values of one cycle, in a fixed order: the resolved base (6) and end-effector (3) accelerations,
/// the wheel speeds (3), the reference's position (3), rotation (9, column-major) and velocity (3), the
/// commanded end-effector velocity (3), per policy the sums of its metric diagonal and of its
/// acceleration (10), and the four degenerate flags and the wheel limit flag as 0 or 1 (5).
inline void record_cycle(const NavigationOutput& out, std::vector<double>& values) {
  const NavigationTelemetry& tm = out.telemetry;
  for (int k = 0; k < 6; ++k) values.push_back(tm.base_accel_O(k));
  for (int k = 0; k < 3; ++k) values.push_back(tm.ee_accel_B(k));
  for (int k = 0; k < 3; ++k) values.push_back(out.wheels.omega[static_cast<std::size_t>(k)]);
  for (int k = 0; k < 3; ++k) values.push_back(out.base.X_OI.translation()(k));
  for (int k = 0; k < 9; ++k) values.push_back(out.base.X_OI.rotation()(k));
  for (int k = 0; k < 3; ++k) values.push_back(out.base.v_OI_O(k));
  for (int k = 0; k < 3; ++k) values.push_back(tm.ee_velocity_B(k));
  for (const PolicyTelemetry& p : tm.policies) {
    values.push_back(p.metric.sum());
    values.push_back(p.accel.sum());
  }
  values.push_back(tm.base_degenerate ? 1.0 : 0.0);
  values.push_back(tm.base_linear_degenerate ? 1.0 : 0.0);
  values.push_back(tm.base_angular_degenerate ? 1.0 : 0.0);
  values.push_back(tm.ee_degenerate ? 1.0 : 0.0);
  values.push_back(tm.wheel_limited ? 1.0 : 0.0);
}

/// Runs configuration `index` and returns kSequenceCycles * kValuesPerCycle values.
inline std::vector<double> run_sequence(int index) {
  const SequenceConfiguration c = sequence_configuration(index);
  NavigationCycle cycle(c.params, c.extrinsics);
  SequenceRandom rng(0x5eed0000u + static_cast<std::uint64_t>(index));
  std::vector<double> values;
  values.reserve(static_cast<std::size_t>(kSequenceCycles * kValuesPerCycle));

  NavigationInputs in;
  in.X_OI = geometry::RigidTransform(geometry::exp_so3(Eigen::Vector3d(0.01, -0.02, rng.uniform(-3.0, 3.0))),
                                     Eigen::Vector3d(2.0, 2.0, 2.71));
  in.X_BO = geometry::RigidTransform(geometry::exp_so3(Eigen::Vector3d(0.0, 0.0, rng.uniform(-3.0, 3.0))),
                                     Eigen::Vector3d(0.1, 0.05, 0.0));
  in.t_ns = 1'000'000'000;
  for (int n = 0; n < kSequenceCycles; ++n) {
    // The estimate: near the last reference, or somewhere else entirely now and then.
    if (n > 0 && !rng.chance(0.15)) {
      const BaseReference& ref = cycle.last().base;
      const Eigen::Vector3d rotation_noise = rng.vector(0.04);
      const Eigen::Vector3d position_noise = rng.vector(0.01);
      in.X_OI = geometry::RigidTransform(geometry::exp_so3(rotation_noise) * ref.X_OI.rotation(),
                                         ref.X_OI.translation() + position_noise);
      in.v_OI_O = ref.v_OI_O + rng.vector(0.01);
    } else {
      const Eigen::Vector3d tilt = rng.box(Eigen::Vector3d(-0.05, -0.05, -3.1), Eigen::Vector3d(0.05, 0.05, 3.1));
      in.X_OI = geometry::RigidTransform(geometry::exp_so3(tilt), Eigen::Vector3d(2.0, 2.0, 2.7) + rng.vector(0.3));
      in.v_OI_O = rng.vector(0.1);
    }
    in.w_OI_I = rng.vector(0.1);
    if (rng.chance(0.2)) {
      const double heading = rng.uniform(-3.0, 3.0);
      const Eigen::Vector3d offset = rng.vector(0.05);
      in.X_BO = geometry::RigidTransform(geometry::exp_so3(Eigen::Vector3d(0.0, 0.0, heading)),
                                         Eigen::Vector3d(0.1, 0.05, 0.0) + offset);
    }
    in.has_tool_pose = rng.chance(0.85);
    const Eigen::Vector3d tool_rotation = rng.box(Eigen::Vector3d(-0.02, -0.02, -0.5), Eigen::Vector3d(0.02, 0.02, 0.5));
    const Eigen::Vector3d p_ST = rng.box(Eigen::Vector3d(-0.02, -0.02, 0.095), Eigen::Vector3d(0.02, 0.02, 0.12));
    in.X_ST = geometry::RigidTransform(geometry::exp_so3(tool_rotation), p_ST);
    in.has_depth = rng.chance(0.85);
    in.depth = rng.uniform(0.14, 0.35);
    in.spring_tare = rng.uniform(0.0, 0.004);
    const Eigen::Vector3d p_BT = (in.X_BO * in.X_OI * c.extrinsics.X_IS * in.X_ST).translation();
    in.p_BT_target = p_BT + (rng.chance(0.3) ? rng.vector(0.4) : rng.vector(0.02));
    const bool moving = rng.chance(0.3);
    in.v_BT_target = moving ? rng.planar(0.05) : Eigen::Vector2d::Zero();
    in.a_BT_target = moving ? rng.planar(0.1) : Eigen::Vector2d::Zero();
    // The station: far (either branch of prism tracking, by the heading), or above the base (invalid).
    const Eigen::Vector3d p_BI = (in.X_BO * in.X_OI).translation();
    in.p_B_station = rng.chance(0.1) ? Eigen::Vector3d(p_BI.x() + 0.01, p_BI.y(), 1.6)
                                     : rng.box(Eigen::Vector3d(-1.0, -1.0, 1.6), Eigen::Vector3d(4.0, 4.0, 1.6));
    for (bool& e : in.enabled) e = rng.chance(0.8);
    if (rng.chance(0.05)) in.enabled = rmp::kAllPoliciesOff;
    in.has_base_goal = rng.chance(0.3);
    in.base_goal_z = rng.chance(0.5);
    in.p_OI_goal = in.X_OI.translation() + rng.vector(0.5);
    in.v_OI_goal = rng.chance(0.5) ? rng.vector(0.05) : Eigen::Vector3d::Zero();
    in.a_OI_goal = rng.chance(0.5) ? rng.vector(0.05) : Eigen::Vector3d::Zero();
    cycle.set_forced_off(static_cast<rmp::PolicyId>(n % rmp::kPolicyCount), rng.chance(0.1));
    if (rng.chance(0.1)) cycle.reset_end_effector();
    // 5 ms, jittered; a repeated stamp (nothing integrated) and a late cycle (clamped) now and then.
    const double jitter = rng.unit();
    in.t_ns += jitter < 0.05 ? 0 : jitter > 0.95 ? 80'000'000 : 4'000'000 + static_cast<TimeNs>(jitter * 2'000'000);
    record_cycle(cycle.step(in), values);
  }
  return values;
}

}  // namespace plumbline::control::testing
