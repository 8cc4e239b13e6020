#include "core/control/omni_wheel_kinematics.hpp"

#include <Eigen/LU>
#include <cassert>
#include <cmath>

namespace plumbline::control {

OmniWheelKinematics::OmniWheelKinematics(const OmniWheelGeometry& geometry) {
  assert(geometry.wheel_radius > 0.0 && geometry.mount_radius > 0.0);
  for (int i = 0; i < 3; ++i) {
    const double theta = geometry.first_wheel_angle + i * 2.0 * M_PI / 3.0;
    M_.row(i) << -std::sin(theta), std::cos(theta), geometry.mount_radius;
  }
  M_ /= geometry.wheel_radius;
  M_inverse_ = M_.inverse();
}

}  // namespace plumbline::control
