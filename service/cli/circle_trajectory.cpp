#include "service/cli/circle_trajectory.hpp"

#include <cassert>
#include <cmath>

namespace plumbline::experiments {

CircleTrajectory::CircleTrajectory(const Eigen::Vector2d& center, double radius, double v_max, double a_max,
                                   double revolutions)
    : center_(center), radius_(radius), v_max_(v_max) {
  const double centripetal = v_max * v_max / radius;
  assert(centripetal < a_max);
  a_t_ = std::sqrt(a_max * a_max - centripetal * centripetal);
  t_accel_ = v_max / a_t_;
  length_ = revolutions * 2.0 * M_PI * radius;
  const double ramps = v_max * t_accel_;  // both ramps together
  t_cruise_ = std::max(0.0, (length_ - ramps) / v_max);
}

CircleSample CircleTrajectory::at(double t) const {
  double s = 0.0, ds = 0.0, dds = 0.0;
  if (t <= 0.0) {
  } else if (t < t_accel_) {
    s = 0.5 * a_t_ * t * t, ds = a_t_ * t, dds = a_t_;
  } else if (t < t_accel_ + t_cruise_) {
    s = 0.5 * a_t_ * t_accel_ * t_accel_ + v_max_ * (t - t_accel_), ds = v_max_;
  } else if (t < duration()) {
    const double tb = t - t_accel_ - t_cruise_;
    s = 0.5 * a_t_ * t_accel_ * t_accel_ + v_max_ * t_cruise_ + v_max_ * tb - 0.5 * a_t_ * tb * tb;
    ds = v_max_ - a_t_ * tb, dds = -a_t_;
  } else {
    s = a_t_ * t_accel_ * t_accel_ + v_max_ * t_cruise_;
  }
  const double phi = s / radius_;
  const Eigen::Vector2d radial(std::cos(phi), std::sin(phi));
  const Eigen::Vector2d tangent(-std::sin(phi), std::cos(phi));
  CircleSample out;
  out.p = center_ + radius_ * radial;
  out.v = ds * tangent;
  out.a = dds * tangent - (ds * ds / radius_) * radial;
  return out;
}

}  // namespace plumbline::experiments
