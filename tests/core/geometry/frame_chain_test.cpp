// The frame chain composed and inverted against poses computed by hand.
#include "core/geometry/frame_chain.hpp"

#include <gtest/gtest.h>

#include "core/geometry/so3.hpp"
#include "tests/support/random_samples.hpp"

namespace plumbline::geometry {
namespace {

using Eigen::Vector3d;

RigidTransform Yaw(double yaw, const Vector3d& p) {
  return RigidTransform(Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix(), p);
}

void expect_near(const Vector3d& a, const Vector3d& b, double tol = 1e-12) {
  EXPECT_LT((a - b).cwiseAbs().maxCoeff(), tol) << a.transpose() << " vs " << b.transpose();
}

TEST(RigidTransform, MapsPointsFromChildToParent) {
  // O is 90 deg yawed and 1 m east of B: O's x axis points north in B.
  const RigidTransform X_BO = Yaw(M_PI / 2, Vector3d(1.0, 0.0, 0.0));
  expect_near(X_BO * Vector3d(2.0, 0.0, 0.0), Vector3d(1.0, 2.0, 0.0));
  expect_near(X_BO.inverse() * Vector3d(1.0, 2.0, 0.0), Vector3d(2.0, 0.0, 0.0));
}

TEST(RigidTransform, InverseAndCompositionAgree) {
  plumbline::testing::Sampler s(31);
  for (int i = 0; i < 1000; ++i) {
    const RigidTransform X_AB(exp_so3(s.rotation_vector()), s.vector3(2.0));
    const RigidTransform X_BC(exp_so3(s.rotation_vector()), s.vector3(2.0));
    EXPECT_TRUE((X_AB * X_AB.inverse()).is_nearly_equal_to(RigidTransform::identity(), 1e-14));
    EXPECT_TRUE((X_AB * X_BC).inverse().is_nearly_equal_to(X_BC.inverse() * X_AB.inverse(), 1e-13));
    const Vector3d p_C = s.vector3(1.0);
    expect_near((X_AB * X_BC) * p_C, X_AB * (X_BC * p_C), 1e-13);
    EXPECT_LT(((X_AB * X_BC).matrix() - X_AB.matrix() * X_BC.matrix()).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(FrameChain, PenTipInBuildingByHand) {
  // O: yawed +90 deg, at (10, 20, 0) in B. I: 3 m up in O, yawed -90 deg (so I is aligned with B).
  // S: 0.06 m above I. T: 0.1 m above S and 5 mm along S's x. Then T in B is
  //   p_BT = (10, 20, 0) + R_BO * (0, 0, 3) + R_BI * (0.005, 0, 0.16) = (10.005, 20, 3.16).
  const RigidTransform X_BO = Yaw(M_PI / 2, Vector3d(10.0, 20.0, 0.0));
  const RigidTransform X_OI = Yaw(-M_PI / 2, Vector3d(0.0, 0.0, 3.0));
  RobotExtrinsics extrinsics;
  extrinsics.X_IS = RigidTransform(Vector3d(0.0, 0.0, 0.06));
  const RigidTransform X_ST(Vector3d(0.005, 0.0, 0.10));
  const RigidTransform X_BT = pen_tip_in_building(X_BO, X_OI, extrinsics, X_ST);
  expect_near(X_BT.translation(), Vector3d(10.005, 20.0, 3.16));
  EXPECT_LT((X_BT.rotation() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(FrameChain, PrismAndVioSensorByHand) {
  // I at (1, 2, 3) in O, yawed 90 deg: the prism 0.15 m along I's y lies 0.15 m along -x of O.
  const RigidTransform X_OI = Yaw(M_PI / 2, Vector3d(1.0, 2.0, 3.0));
  RobotExtrinsics e;
  e.p_IP = Vector3d(0.0, 0.15, -0.12);
  e.X_IV = RigidTransform(Vector3d(0.10, 0.0, -0.05));
  expect_near(prism_in_odometry(X_OI, e), Vector3d(0.85, 2.0, 2.88));
  expect_near(vio_sensor_in_odometry(X_OI, e).translation(), Vector3d(1.0, 2.1, 2.95));
  // With O shifted 5 m north in B and not rotated, the prism moves with it.
  const RigidTransform X_BO(Vector3d(0.0, 5.0, 0.0));
  expect_near(prism_in_building(X_BO, X_OI, e), Vector3d(0.85, 7.0, 2.88));
}

}  // namespace
}  // namespace plumbline::geometry
