// The tool pose at a cycle's time from an older tool-camera sample: unchanged while the platform rides
// with the base; while the ceiling holds it, the base's motion since the sample is taken out and the
// wheels' commanded motion put in.
#include <gtest/gtest.h>

#include <cmath>

#include "core/control/tool_pose_predictor.hpp"
#include "core/geometry/so3.hpp"

namespace plumbline::control {
namespace {

using geometry::RigidTransform;
constexpr TimeNs kCycle = 5 * kNsPerMillisecond;
const Eigen::Vector3d kStill = Eigen::Vector3d::Zero();  // (v_x, v_y, w_z) in B
const Eigen::Matrix3d kLevel = Eigen::Matrix3d::Identity();  // R_BO

// A tool 0.1 m above S, 3 mm to the side, yawed 0.2 rad.
const RigidTransform kSample(geometry::rotation_z(0.2), Eigen::Vector3d(0.003, 0.0, 0.1));

void expect_near(const RigidTransform& a, const RigidTransform& b, double tol) {
  EXPECT_LT((a.translation() - b.translation()).norm(), tol) << a.translation().transpose() << " vs "
                                                              << b.translation().transpose();
  EXPECT_LT((a.rotation() - b.rotation()).norm(), tol);
}

// Base poses every cycle from t = 0: S moving along O's x at `speed` and yawing at `yaw_rate`.
ToolPosePredictor moving_base(int cycles, double speed, double yaw_rate = 0.0) {
  ToolPosePredictor p;
  for (int i = 0; i <= cycles; ++i) {
    const double t = to_seconds(i * kCycle);
    p.add_base_pose(i * kCycle, RigidTransform(geometry::rotation_z(yaw_rate * t), Eigen::Vector3d(speed * t, 1.0, 2.0)));
  }
  return p;
}

TEST(ToolPosePredictor, FreeThePlatformRidesWithTheBase) {
  const ToolPosePredictor p = moving_base(10, 0.05);
  expect_near(p.predict(10 * kCycle, 4 * kCycle, kSample, kLevel, kStill, false), kSample, 1e-15);
}

TEST(ToolPosePredictor, HeldTheBasesMotionSinceTheSampleIsTakenOut) {
  const ToolPosePredictor p = moving_base(10, 0.05);  // the base moved 1.5 mm in the sample's 30 ms
  const RigidTransform X_ST = p.predict(10 * kCycle, 4 * kCycle, kSample, kLevel, kStill, true);
  EXPECT_NEAR(X_ST.translation().x(), 0.003 - 0.0015, 1e-12);
  EXPECT_NEAR(X_ST.translation().y(), 0.0, 1e-12);
  EXPECT_NEAR(X_ST.translation().z(), 0.1, 1e-12);
  EXPECT_NEAR(geometry::yaw_of(X_ST.rotation()), 0.2, 1e-12);
}

TEST(ToolPosePredictor, HeldTheToolInOIsKeptWhenTheBaseTurns) {
  const ToolPosePredictor p = moving_base(10, 0.02, 0.5);
  RigidTransform X_OS_sample, X_OS_now;
  ASSERT_TRUE(p.base_pose_at(4 * kCycle, X_OS_sample));
  ASSERT_TRUE(p.base_pose_at(10 * kCycle, X_OS_now));
  const RigidTransform X_ST = p.predict(10 * kCycle, 4 * kCycle, kSample, kLevel, kStill, true);
  expect_near(X_OS_now * X_ST, X_OS_sample * kSample, 1e-12);
}

TEST(ToolPosePredictor, HeldTheWheelsCommandedMotionOverTheSamplesAgeIsAdded) {
  const ToolPosePredictor p = moving_base(10, 0.0);
  const RigidTransform X_ST = p.predict(10 * kCycle, 4 * kCycle, kSample, kLevel, Eigen::Vector3d(0.05, -0.02, 1.0), true);
  EXPECT_NEAR(X_ST.translation().x(), 0.003 + 0.05 * 0.03, 1e-12);
  EXPECT_NEAR(X_ST.translation().y(), -0.02 * 0.03, 1e-12);
  EXPECT_NEAR(X_ST.translation().z(), 0.1, 1e-12);
  EXPECT_NEAR(geometry::yaw_of(X_ST.rotation()), 0.2 + 0.03, 1e-12);
}

TEST(ToolPosePredictor, TheWheelsVelocityInBIsTurnedIntoO) {
  const ToolPosePredictor p = moving_base(10, 0.0);
  const Eigen::Matrix3d R_BO = geometry::rotation_z(M_PI / 2.0);  // O's x is B's y
  const RigidTransform X_ST = p.predict(10 * kCycle, 4 * kCycle, kSample, R_BO, Eigen::Vector3d(0.05, 0.0, 0.0), true);
  EXPECT_NEAR(X_ST.translation().x(), 0.003, 1e-12);
  EXPECT_NEAR(X_ST.translation().y(), -0.05 * 0.03, 1e-12);  // along B's x is along O's -y
}

TEST(ToolPosePredictor, InterpolatesTheBasePoseBetweenCycles) {
  const ToolPosePredictor p = moving_base(10, 0.05, 0.5);
  RigidTransform X_OS;
  ASSERT_TRUE(p.base_pose_at(4 * kCycle + kCycle / 2, X_OS));
  const double t = to_seconds(4 * kCycle + kCycle / 2);
  EXPECT_NEAR(X_OS.translation().x(), 0.05 * t, 1e-12);
  EXPECT_NEAR(geometry::yaw_of(X_OS.rotation()), 0.5 * t, 1e-9);
  EXPECT_FALSE(p.base_pose_at(-1, X_OS));
  EXPECT_FALSE(p.base_pose_at(10 * kCycle + 1, X_OS));
}

TEST(ToolPosePredictor, ASampleOlderThanTheHistoryIsReturnedUnchanged) {
  const ToolPosePredictor p = moving_base(200, 0.05);  // 1 s of poses, 250 ms kept
  const TimeNs now = 200 * kCycle;
  expect_near(p.predict(now, now - 300 * kNsPerMillisecond, kSample, kLevel, kStill, true), kSample, 1e-15);
  const RigidTransform X_ST = p.predict(now, now - 200 * kNsPerMillisecond, kSample, kLevel, kStill, true);
  EXPECT_NEAR(X_ST.translation().x(), 0.003 - 0.05 * 0.2, 1e-12);
}

TEST(ToolPosePredictor, AtMostItsCapacityOfPosesIsKept) {
  ToolPosePredictor p;
  for (int i = 0; i <= 1000; ++i) {  // 1 kHz: the 64 newest poses, 63 ms, of the 250 ms asked for
    p.add_base_pose(i * kNsPerMillisecond, RigidTransform(Eigen::Vector3d(0.05 * i * 1e-3, 1.0, 2.0)));
  }
  const TimeNs now = 1000 * kNsPerMillisecond;
  RigidTransform X_OS;
  EXPECT_FALSE(p.base_pose_at(now - 64 * kNsPerMillisecond, X_OS));
  ASSERT_TRUE(p.base_pose_at(now - 63 * kNsPerMillisecond, X_OS));
  EXPECT_NEAR(X_OS.translation().x(), 0.05 * 0.937, 1e-12);
}

TEST(ToolPosePredictor, TimeGoingBackStartsTheHistoryOver) {
  ToolPosePredictor p = moving_base(10, 0.05);
  p.add_base_pose(0, RigidTransform(Eigen::Vector3d(5.0, 0.0, 0.0)));
  RigidTransform X_OS;
  EXPECT_FALSE(p.base_pose_at(kCycle, X_OS));
  ASSERT_TRUE(p.base_pose_at(0, X_OS));
  EXPECT_EQ(X_OS.translation().x(), 5.0);
}

}  // namespace
}  // namespace plumbline::control
