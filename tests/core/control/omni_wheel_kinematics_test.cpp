// Omni-wheel kinematics: forward(inverse(v)) = v, and the wheel speeds of the nominal geometry's
// formula omega_i r = -sin(theta_i) v_x + cos(theta_i) v_y + R w_z.
#include "core/control/omni_wheel_kinematics.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/support/random_samples.hpp"

namespace plumbline::control {
namespace {

TEST(OmniWheelKinematics, ForwardOfInverseIsIdentityForRandomTwists) {
  const OmniWheelKinematics k(OmniWheelGeometry{});
  testing::Sampler s(51);
  for (int trial = 0; trial < 1000; ++trial) {
    const Eigen::Vector3d v(s.normal(0.05), s.normal(0.05), s.normal(0.5));
    EXPECT_LT((k.forward(k.inverse(v)) - v).norm(), 1e-15 + 1e-13 * v.norm());
    const Eigen::Vector3d omega(s.normal(3.0), s.normal(3.0), s.normal(3.0));
    EXPECT_LT((k.inverse(k.forward(omega)) - omega).norm(), 1e-12 * omega.norm());
  }
}

TEST(OmniWheelKinematics, WheelSpeedsFollowTheNominalGeometry) {
  const OmniWheelGeometry g;
  const OmniWheelKinematics k(g);
  // Spinning in place: every wheel rolls at R w / r.
  const Eigen::Vector3d spin = k.inverse(Eigen::Vector3d(0.0, 0.0, 1.0));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(spin(i), g.mount_radius / g.wheel_radius, 1e-15);
  // Wheel 0 sits at 90 deg and drives along -x: moving -x at v turns it at v / r and the other two,
  // 120 deg away, at -v / (2 r).
  const double v = 0.04;
  const Eigen::Vector3d omega = k.inverse(Eigen::Vector3d(-v, 0.0, 0.0));
  EXPECT_NEAR(omega(0), v / g.wheel_radius, 1e-15);
  EXPECT_NEAR(omega(1), -0.5 * v / g.wheel_radius, 1e-15);
  EXPECT_NEAR(omega(2), -0.5 * v / g.wheel_radius, 1e-15);
}

}  // namespace
}  // namespace plumbline::control
