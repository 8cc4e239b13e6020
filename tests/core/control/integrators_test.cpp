// Reference integration of the base and the end-effector: exact double integration within the limits,
// clipping at them, no wind-up against a held-back base, braking when nothing acts.
#include <gtest/gtest.h>

#include <cmath>

#include "core/control/base_reference_integrator.hpp"
#include "core/control/end_effector_integrator.hpp"
#include "core/geometry/so3.hpp"

namespace plumbline::control {
namespace {

using geometry::RigidTransform;
using Vector6 = Eigen::Matrix<double, 6, 1>;
constexpr double kDt = 0.005;

Vector6 accel(double ax, double ay, double az, double alpha_z = 0.0) {
  Vector6 a;
  a << ax, ay, az, 0.0, 0.0, alpha_z;
  return a;
}

TEST(BaseReferenceIntegrator, IntegratesTheAccelerationTwice) {
  BaseReferenceIntegrator base(BaseReferenceLimits{});
  const RigidTransform start(Eigen::Vector3d(2.0, 2.0, 1.0));
  base.reset(start, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  RigidTransform estimate = start;
  for (int i = 0; i < 200; ++i) {  // 1 s of 0.2 m/s^2 along x, base following exactly
    const BaseReference& r = base.step(i, accel(0.2, 0.0, 0.0), false, false, estimate, base.reference().v_OI_O,
                                       Eigen::Vector3d::Zero(), kDt);
    estimate = r.X_OI;
  }
  EXPECT_NEAR(base.reference().v_OI_O.x(), 0.2, 1e-12);
  // Semi-implicit Euler: p = a dt^2 n (n + 1) / 2.
  EXPECT_NEAR(base.reference().X_OI.translation().x() - 2.0, 0.2 * kDt * kDt * 200 * 201 / 2, 1e-12);
  EXPECT_NEAR(base.reference().a_OI_O.x(), 0.2, 1e-15);
}

TEST(BaseReferenceIntegrator, ClipsAccelerationAndVelocity) {
  const BaseReferenceLimits limits;
  BaseReferenceIntegrator base(limits);
  RigidTransform estimate(Eigen::Vector3d(2.0, 2.0, 1.0));
  base.reset(estimate, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const BaseReference& first = base.step(0, accel(30.0, 40.0, 0.0, 50.0), false, false, estimate, Eigen::Vector3d::Zero(),
                                         Eigen::Vector3d::Zero(), kDt);
  EXPECT_NEAR(first.a_OI_O.norm(), limits.max_linear_accel, 1e-12);
  EXPECT_NEAR(first.alpha_OI_I.norm(), limits.max_angular_accel, 1e-12);
  for (int i = 1; i < 2000; ++i) {
    estimate = base.step(i, accel(30.0, 40.0, 0.0, 50.0), false, false, estimate, base.reference().v_OI_O,
                         Eigen::Vector3d::Zero(), kDt).X_OI;
  }
  EXPECT_NEAR(base.reference().v_OI_O.norm(), limits.max_linear_velocity, 1e-12);
  EXPECT_NEAR(base.reference().w_OI_I.norm(), limits.max_angular_velocity, 1e-12);
}

TEST(BaseReferenceIntegrator, CannotWindUpAgainstAHeldBackBase) {
  const BaseReferenceLimits limits;
  BaseReferenceIntegrator base(limits);
  const RigidTransform held(Eigen::Vector3d(2.0, 2.0, 2.7));  // pressed against the ceiling, not moving
  base.reset(held, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  for (int i = 0; i < 4000; ++i) {
    base.step(i, accel(0.3, 0.0, 0.5, 0.4), false, false, held, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), kDt);
  }
  const BaseReference& r = base.reference();
  EXPECT_NEAR(r.X_OI.translation().x() - 2.0, limits.max_horizontal_lead, 1e-12);
  EXPECT_NEAR(r.X_OI.translation().z() - 2.7, limits.max_vertical_lead, 1e-12);
  EXPECT_NEAR(geometry::log_so3(r.X_OI.rotation()).norm(), limits.max_angle_lead, 1e-9);
  // The velocity carrying it outward is gone, so once the push stops it comes back at once.
  EXPECT_LT(r.v_OI_O.x(), 0.3 * kDt + 1e-12);
  EXPECT_LT(r.v_OI_O.z(), 0.5 * kDt + 1e-12);
  base.step(4000, accel(-0.3, 0.0, 0.0), false, false, held, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), kDt);
  EXPECT_LT(base.reference().X_OI.translation().x() - 2.0, limits.max_horizontal_lead);
}

TEST(BaseReferenceIntegrator, StaysLevelWhenTheBaseTiltsBeyondTheLead) {
  // A base tilted 30 deg (a torque, a push) and turned 0.1 rad: the level reference keeps roll and pitch
  // zero and pulls it back; only its heading is held within the lead of the base's.
  const BaseReferenceLimits limits;
  ASSERT_TRUE(limits.level_attitude);
  BaseReferenceIntegrator base(limits);
  const RigidTransform level(Eigen::Vector3d(2.0, 2.0, 1.0));
  base.reset(level, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  const Eigen::Matrix3d R_tilted = geometry::rotation_z(0.1) * geometry::exp_so3(Eigen::Vector3d(0.52, 0.0, 0.0));
  const RigidTransform tilted(R_tilted, level.translation());
  const Eigen::Vector3d tipping(0.5, 0.0, 0.0);  // still tipping at 0.5 rad/s
  for (int i = 0; i < 100; ++i) {
    base.step(i, accel(0.0, 0.0, 0.0), false, true, tilted, Eigen::Vector3d::Zero(), tipping, kDt);
  }
  const BaseReference& r = base.reference();
  EXPECT_NEAR(r.X_OI.rotation()(2, 2), 1.0, 1e-12);  // level
  EXPECT_NEAR(r.w_OI_I.head<2>().norm(), 0.0, 1e-12);  // not tipping with the base
  EXPECT_NEAR(geometry::yaw_of(r.X_OI.rotation()), 0.0, 1e-12);  // heading within the lead: kept
  // The heading beyond the lead is held on it, on the side it leads.
  for (int i = 100; i < 2100; ++i) {
    base.step(i, accel(0.0, 0.0, 0.0, 0.4), false, false, tilted, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), kDt);
  }
  EXPECT_NEAR(base.reference().X_OI.rotation()(2, 2), 1.0, 1e-12);
  EXPECT_NEAR(geometry::yaw_of(base.reference().X_OI.rotation()), 0.1 + limits.max_angle_lead, 1e-9);
  EXPECT_LT(base.reference().w_OI_I.z(), 0.4 * kDt + 1e-12);  // its outward turn rate removed
}

TEST(BaseReferenceIntegrator, BrakesToRestWhenNoPolicyActs) {
  const BaseReferenceLimits limits;
  BaseReferenceIntegrator base(limits);
  RigidTransform estimate(Eigen::Vector3d(2.0, 2.0, 1.0));
  base.reset(estimate, Eigen::Vector3d(0.3, 0.0, 0.0), Eigen::Vector3d(0.0, 0.0, 0.2));
  for (int i = 0; i < 100; ++i) {
    estimate = base.step(i, Vector6::Constant(std::nan("")), true, true, estimate, base.reference().v_OI_O,
                         base.reference().w_OI_I, kDt).X_OI;
  }
  EXPECT_EQ(base.reference().v_OI_O.norm(), 0.0);
  EXPECT_EQ(base.reference().w_OI_I.norm(), 0.0);
  EXPECT_TRUE(base.reference().X_OI.translation().allFinite());
}

TEST(EndEffectorIntegrator, RotatesTheVelocityIntoTAndMapsItToTheWheels) {
  const OmniWheelGeometry wheels;
  EndEffectorIntegrator ee(EndEffectorLimits{}, wheels);
  // T yawed +90 deg in B: moving +x in B is moving -y in T.
  const Eigen::Matrix3d R_BT = geometry::exp_so3(Eigen::Vector3d(0, 0, M_PI / 2));
  EndEffectorIntegrator::Output out;
  for (int i = 0; i < 10; ++i) out = ee.step(Eigen::Vector3d(0.2, 0.0, 0.0), false, R_BT, kDt);
  EXPECT_NEAR(ee.velocity_B().x(), 0.2 * 10 * kDt, 1e-15);
  EXPECT_NEAR(out.twist_T.y(), -0.2 * 10 * kDt, 1e-15);
  EXPECT_NEAR(out.twist_T.x(), 0.0, 1e-15);
  EXPECT_LT((ee.kinematics().forward(out.omega) - out.twist_T).norm(), 1e-15);
}

TEST(EndEffectorIntegrator, KeepsTheDirectionAtTheWheelLimitAndBrakesWhenOff) {
  OmniWheelGeometry wheels;
  wheels.max_wheel_speed = 1.0;  // tight, so the speed limit of 0.08 m/s is not the first to act
  EndEffectorIntegrator ee(EndEffectorLimits{}, wheels);
  const Eigen::Vector3d a(0.3, 0.4, 0.0);
  EndEffectorIntegrator::Output out;
  for (int i = 0; i < 400; ++i) out = ee.step(a, false, Eigen::Matrix3d::Identity(), kDt);
  EXPECT_TRUE(out.wheel_limited);
  EXPECT_NEAR(out.omega.cwiseAbs().maxCoeff(), 1.0, 1e-12);
  EXPECT_NEAR(out.twist_T.head<2>().normalized().dot(a.head<2>().normalized()), 1.0, 1e-12);
  EXPECT_NEAR(ee.velocity_B().head<2>().norm(), out.twist_T.head<2>().norm(), 1e-15);  // no wind-up
  for (int i = 0; i < 100; ++i) out = ee.step(Eigen::Vector3d::Zero(), true, Eigen::Matrix3d::Identity(), kDt);
  EXPECT_EQ(ee.velocity_B().norm(), 0.0);
  EXPECT_EQ(out.omega.norm(), 0.0);
}

}  // namespace
}  // namespace plumbline::control
