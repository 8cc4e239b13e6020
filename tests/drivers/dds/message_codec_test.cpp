#include "drivers/dds/message_codec.hpp"

#include <gtest/gtest.h>

#include "core/geometry/so3.hpp"

namespace plumbline::drivers::dds {
namespace {

TEST(MessageCodec, SamplesAndCommandsRoundTrip) {
  const ImuSample imu{123456789, {0.1, -0.2, 9.81}, {0.01, 0.02, -0.03}};
  const ImuSample imu2 = from_msg(to_msg(imu));
  EXPECT_EQ(imu2.t_ns, imu.t_ns);
  EXPECT_EQ(imu2.accel_I, imu.accel_I);
  EXPECT_EQ(imu2.gyro_I, imu.gyro_I);

  const geometry::RigidTransform X(geometry::exp_so3(Eigen::Vector3d(0.1, 0.2, 0.3)), Eigen::Vector3d(1, 2, 3));
  const VioSample vio2 = from_msg(to_msg(VioSample{5, X}));
  EXPECT_TRUE(vio2.X_OV.is_nearly_equal_to(X, 1e-15));

  BaseReference ref;
  ref.t_ns = 42;
  ref.X_OI = X;
  ref.v_OI_O = {1, 2, 3};
  ref.w_OI_I = {4, 5, 6};
  ref.a_OI_O = {7, 8, 9};
  ref.alpha_OI_I = {10, 11, 12};
  const BaseReference ref2 = from_msg(to_msg(ref));
  EXPECT_EQ(ref2.t_ns, 42);
  EXPECT_TRUE(ref2.X_OI.is_nearly_equal_to(X, 1e-15));
  EXPECT_EQ(ref2.alpha_OI_I, ref.alpha_OI_I);
  EXPECT_FALSE(ref2.feedback.valid);
  ref.feedback = {true, X.inverse(), {13, 14, 15}};
  const BaseReference ref3 = from_msg(to_msg(ref));
  EXPECT_TRUE(ref3.feedback.valid);
  EXPECT_TRUE(ref3.feedback.X_OI.is_nearly_equal_to(X.inverse(), 1e-15));
  EXPECT_EQ(ref3.feedback.v_OI_O, Eigen::Vector3d(13, 14, 15));

  const WheelSpeedCommand w2 = from_msg(to_msg(WheelSpeedCommand{7, {1.5, -2.5, 3.5}}));
  EXPECT_EQ(w2.omega, (std::array<double, 3>{1.5, -2.5, 3.5}));
  EXPECT_TRUE(from_msg(to_msg(PenCommand{9, true})).extend);
  EXPECT_EQ(from_msg(to_msg(DepthSample{3, 0.82})).distance, 0.82);
  EXPECT_EQ(from_msg(to_msg(PrismSample{3, {1, 2, 3}})).p_BP, Eigen::Vector3d(1, 2, 3));
}

}  // namespace
}  // namespace plumbline::drivers::dds
