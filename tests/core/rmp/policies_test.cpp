// The five policies: metric masks of the paper's Table 3, directions of their accelerations, the spring
// loading's metric decay, prism tracking's Jacobian (against a numerical one), target choice and wrapping.
#include "core/rmp/policies.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "core/geometry/so3.hpp"
#include "core/rmp/policy_id.hpp"
#include "tests/support/random_samples.hpp"

namespace plumbline::rmp {
namespace {

using geometry::RigidTransform;

Vector6 mask(std::initializer_list<double> v) {
  Vector6 m;
  int i = 0;
  for (double x : v) m(i++) = x;
  return m;
}

// A base in hover under the ceiling, in contact, every input present.
PolicyInputs hovering() {
  PolicyInputs in;
  in.X_OI = RigidTransform(Eigen::Vector3d(2.0, 2.0, 2.7));
  in.X_ST = RigidTransform(Eigen::Vector3d(0.0, 0.0, 0.110));  // 10 mm compression
  in.has_tool_pose = true;
  in.depth = 0.30;
  in.has_depth = true;
  in.p_BT_target = Eigen::Vector3d(2.0, 2.0, 3.0);
  in.p_B_station = Eigen::Vector3d(1.0, 1.0, 1.6);
  return in;
}

const geometry::RobotExtrinsics kExtrinsics;

TEST(Policies, NamesAreTheServiceInterfaceNames) {
  EXPECT_EQ(name_of(PolicyId::kEeNavigation), "ee_navigation");
  EXPECT_EQ(name_of(PolicyId::kSpringLoading), "spring_loading");
  EXPECT_EQ(name_of(PolicyId::kDepthServoing), "depth_servoing");
  EXPECT_EQ(name_of(PolicyId::kEeFollowing), "ee_following");
  EXPECT_EQ(name_of(PolicyId::kPrismTracking), "prism_tracking");
  EXPECT_EQ(policy_from_name("prism_tracking"), PolicyId::kPrismTracking);
  EXPECT_FALSE(policy_from_name("prism").has_value());
}

TEST(Policies, MetricMasksAreThoseOfThePapersTable3) {
  const PolicyParams p;
  const PolicyInputs in = hovering();
  auto nonzero = [](const Vector6& m) { return (m.array() != 0.0).cast<double>().matrix().eval(); };
  EXPECT_EQ(nonzero(ee_navigation(in, kExtrinsics, p.ee_navigation).task.metric), mask({1, 1, 0, 0, 0, 0}));
  EXPECT_EQ(nonzero(spring_loading(in, kExtrinsics, p.spring_loading).task.metric), mask({0, 0, 1, 0, 0, 0}));
  EXPECT_EQ(nonzero(depth_servoing(in, p.depth_servoing).task.metric), mask({0, 0, 1, 0, 0, 0}));
  EXPECT_EQ(nonzero(ee_following(in, kExtrinsics, p.ee_following).task.metric), mask({1, 1, 0, 0, 0, 0}));
  EXPECT_EQ(nonzero(prism_tracking(in, kExtrinsics, p.prism_tracking).task.metric), mask({0, 0, 0, 0, 0, 1}));
}

TEST(Policies, MissingInputsSwitchAPolicyOff) {
  const PolicyParams p;
  PolicyInputs in = hovering();
  in.has_tool_pose = false;
  in.has_depth = false;
  EXPECT_FALSE(ee_navigation(in, kExtrinsics, p.ee_navigation).valid);
  EXPECT_EQ(ee_navigation(in, kExtrinsics, p.ee_navigation).task.metric, Vector6::Zero());
  EXPECT_EQ(spring_loading(in, kExtrinsics, p.spring_loading).task.metric, Vector6::Zero());
  EXPECT_EQ(depth_servoing(in, p.depth_servoing).task.metric, Vector6::Zero());
  EXPECT_EQ(ee_following(in, kExtrinsics, p.ee_following).task.metric, Vector6::Zero());
  in.p_B_station = in.X_OI.translation() + Eigen::Vector3d(0.01, 0.0, -1.0);  // right below the base
  EXPECT_FALSE(prism_tracking(in, kExtrinsics, p.prism_tracking).valid);
}

TEST(Policies, EndEffectorNavigationDrivesThePenTipTowardTheTargetInB) {
  const PolicyParams p;
  PolicyInputs in = hovering();
  // O is yawed 90 deg in B: the tip still has to move toward the target in B.
  in.X_BO = RigidTransform(geometry::exp_so3(Eigen::Vector3d(0, 0, M_PI / 2)), Eigen::Vector3d(0.5, 0.0, 0.0));
  const Eigen::Vector3d p_BT = geometry::pen_tip_in_building(in.X_BO, in.X_OI, kExtrinsics, in.X_ST).translation();
  in.p_BT_target = p_BT + Eigen::Vector3d(0.03, -0.04, 0.0);
  const PolicyValue v = ee_navigation(in, kExtrinsics, p.ee_navigation);
  EXPECT_NEAR(v.task.f.head<2>().normalized().dot(Eigen::Vector2d(0.6, -0.8)), 1.0, 1e-12);
  EXPECT_EQ(v.R_XC, Eigen::Matrix3d::Identity());
  // Moving toward the target is braked.
  in.v_ee_B = Eigen::Vector2d(0.06, -0.08);
  EXPECT_LT(ee_navigation(in, kExtrinsics, p.ee_navigation).task.f.head<2>().dot(Eigen::Vector2d(0.6, -0.8)),
            v.task.f.head<2>().dot(Eigen::Vector2d(0.6, -0.8)));
}

TEST(Policies, SpringLoadingPushesUpToItsSetPointAndItsMetricDecaysAbove) {
  const SpringLoadingParams p;
  PolicyInputs in = hovering();
  // 10 mm compression (p_ST z = 0.110) below the 15 mm set point: push up along z_S.
  PolicyValue v = spring_loading(in, kExtrinsics, p);
  EXPECT_GT(v.task.f.z(), 0.0);
  EXPECT_EQ(v.task.metric.z(), p.weight);
  // 20 mm: pull back, with the metric w exp(-k (c - c*)).
  in.X_ST = RigidTransform(Eigen::Vector3d(0.0, 0.0, 0.100));
  v = spring_loading(in, kExtrinsics, p);
  EXPECT_LT(v.task.f.z(), 0.0);
  EXPECT_NEAR(v.task.metric.z(), p.weight * std::exp(-p.decay * 0.005), 1e-12);
  // Tilted base: the task axes stay O's (gravity-aligned), J = I: pushing along a tilted z_S would drag
  // the reference sideways.
  in.X_OI.set_rotation(geometry::exp_so3(Eigen::Vector3d(0.1, -0.05, 0.7)));
  v = spring_loading(in, kExtrinsics, p);
  EXPECT_EQ(v.R_XC, Eigen::Matrix3d::Identity());
}

TEST(Policies, DepthServoingApproachesTheContactDistance) {
  const DepthServoingParams p;
  PolicyInputs in = hovering();
  in.depth = p.platform_offset + 0.5;  // half a meter to go: up
  EXPECT_GT(depth_servoing(in, p).task.f.z(), 0.0);
  in.depth = p.platform_offset + p.contact_distance;  // at the contact distance, at rest: nothing
  // (to rounding: an ulp of the 0.165 m depth through the near-target stiffness of 94 s^-2 is 3e-15)
  EXPECT_NEAR(depth_servoing(in, p).task.f.z(), 0.0, 1e-14);
  in.depth = p.platform_offset - 0.02;  // pressed in further than the contact distance: down
  EXPECT_LT(depth_servoing(in, p).task.f.z(), 0.0);
}

TEST(Policies, DepthServoingCountsThePlatformTopWhereTheSpringsSagIt) {
  // In flight the platform's weight sags the springs by the tare (3 mm here): its top is that much
  // closer to the depth camera, so the contact distance is reached 3 mm higher up.
  const DepthServoingParams p;
  PolicyInputs in = hovering();
  in.spring_tare = 0.003;
  in.depth = p.platform_offset - in.spring_tare + p.contact_distance;
  EXPECT_NEAR(depth_servoing(in, p).task.f.z(), 0.0, 1e-14);
  in.depth = p.platform_offset + p.contact_distance;  // the unloaded platform would be there: 3 mm to go
  EXPECT_NEAR(depth_servoing(in, p).task.f.z(), attractor_accel(0.003, 0.0, p.attractor), 1e-12);
  EXPECT_GT(depth_servoing(in, p).task.f.z(), 0.0);
}

TEST(Policies, EndEffectorFollowingCentersTheBaseUnderTheTool) {
  const EeFollowingParams p;
  PolicyInputs in = hovering();
  in.X_ST = RigidTransform(Eigen::Vector3d(0.012, -0.005, 0.110));  // tool ahead along +x_S, right
  const PolicyValue v = ee_following(in, kExtrinsics, p);
  EXPECT_NEAR(v.task.f.head<2>().normalized().dot(Eigen::Vector2d(0.012, -0.005).normalized()), 1.0, 1e-12);
  // Following a tool that moves at the base's own velocity adds no braking.
  in.X_ST = RigidTransform(Eigen::Vector3d(0.0, 0.0, 0.110));
  in.v_OI_O = Eigen::Vector3d(0.03, 0.01, 0.0);
  in.v_ee_B = Eigen::Vector2d(0.03, 0.01);
  EXPECT_LT(ee_following(in, kExtrinsics, p).task.f.norm(), 1e-15);
  // A tilted base: the offset is taken horizontally in O (R_OS p_ST), so the lean of p_ST's z does not
  // read as a lateral offset.
  in.v_OI_O.setZero();
  in.v_ee_B.setZero();
  in.X_ST = RigidTransform(Eigen::Vector3d(0.0, 0.0, 0.110));
  in.X_OI.set_rotation(geometry::exp_so3(Eigen::Vector3d(0.05, 0.0, 0.0)));
  const PolicyValue tilted = ee_following(in, kExtrinsics, p);
  const Eigen::Vector3d p_ST_O = in.X_OI.rotation() * kExtrinsics.X_IS.rotation() * in.X_ST.translation();
  EXPECT_EQ(tilted.R_XC, Eigen::Matrix3d::Identity());
  EXPECT_NEAR(tilted.task.f.head<2>().normalized().dot(p_ST_O.head<2>().normalized()), 1.0, 1e-12);
}

TEST(Policies, PrismJacobianMatchesANumericalOne) {
  testing::Sampler s(41);
  const PrismTrackingParams p;
  for (int trial = 0; trial < 200; ++trial) {
    const RigidTransform X_BI(geometry::exp_so3(Eigen::Vector3d(s.normal(0.1), s.normal(0.1), s.uniform(-M_PI, M_PI))),
                              Eigen::Vector3d(s.uniform(2, 10), s.uniform(2, 7), s.uniform(0.5, 2.8)));
    const Eigen::Vector3d station(1.0, 1.0, 1.6);
    const auto d_of = [&](double yaw) {
      const RigidTransform X(X_BI.rotation() * geometry::exp_so3(Eigen::Vector3d(0, 0, yaw)), X_BI.translation());
      return prism_plane_geometry(X, kExtrinsics.p_IP, station, p.min_horizontal_distance).d;
    };
    const PrismPlaneGeometry g = prism_plane_geometry(X_BI, kExtrinsics.p_IP, station, p.min_horizontal_distance);
    ASSERT_TRUE(g.valid);
    const double h = 1e-6;
    EXPECT_NEAR(g.jacobian, (d_of(h) - d_of(-h)) / (2 * h), 1e-8);
    // The documented closed forms: d = -|r_h| sin(phi), and J = -|r_h| cos(phi) when level.
    EXPECT_NEAR(g.d, -g.lever_horizontal * std::sin(g.phi), 1e-12);
  }
}

// A level base at the room's home position with the prism at horizontal angle phi from the station direction.
PolicyInputs prism_at(double phi) {
  PolicyInputs in = hovering();
  const Eigen::Vector3d p_BI = in.X_OI.translation();
  const Eigen::Vector3d to_station = in.p_B_station - p_BI;
  const double station_heading = std::atan2(to_station.y(), to_station.x());
  const double arm_heading = std::atan2(kExtrinsics.p_IP.y(), kExtrinsics.p_IP.x());
  in.X_OI.set_rotation(geometry::exp_so3(Eigen::Vector3d(0, 0, station_heading + phi - arm_heading)));
  return in;
}

TEST(Policies, PrismTrackingYawsThePrismOntoTheStationsSideTheShortWay) {
  const PrismTrackingParams p;
  for (double phi_deg : {5.0, 30.0, 59.0, 61.0, 100.0, 170.0, 179.9}) {
    for (double sign : {1.0, -1.0}) {
      const double phi = sign * phi_deg * M_PI / 180.0;
      const PolicyInputs in = prism_at(phi);
      const PrismPlaneGeometry g = prism_plane_geometry(in.X_BO * in.X_OI, kExtrinsics.p_IP, in.p_B_station,
                                                        p.min_horizontal_distance);
      EXPECT_NEAR(g.phi, phi, 1e-12);
      const PolicyValue v = prism_tracking(in, kExtrinsics, p);
      ASSERT_TRUE(v.valid);
      // The yaw acceleration always reduces |phi|: the far-side zero of d (phi = 180 deg) is never the target,
      // and across +-180 deg the wrapped angle turns the short way.
      EXPECT_LT(v.task.f(5) * phi, 0.0) << "phi " << phi_deg * sign;
      EXPECT_GT(v.task.metric(5), 0.0);
    }
  }
  // At the target nothing happens.
  EXPECT_NEAR(prism_tracking(prism_at(0.0), kExtrinsics, p).task.f(5), 0.0, 1e-12);
}

TEST(Policies, PrismTrackingMetricIsContinuousAcrossTheFallbackSwitch) {
  const PrismTrackingParams p;
  const double eps = 1e-7;
  const double inside = prism_tracking(prism_at(p.plane_max_angle - eps), kExtrinsics, p).task.metric(5);
  const double outside = prism_tracking(prism_at(p.plane_max_angle + eps), kExtrinsics, p).task.metric(5);
  EXPECT_NEAR(inside, outside, 1e-6 * inside);
}

}  // namespace
}  // namespace plumbline::rmp
