#pragma once
// The reference trajectory of experiment E1 (paper "Results", End-effector): a circle of radius r in the
// ceiling plane, run at most v_max and a_max. The arc length s(t) accelerates with the tangential
// acceleration a_t = sqrt(a_max^2 - (v_max^2 / r)^2) (so that with the centripetal part |a| <= a_max),
// cruises at v_max and brakes to rest after the requested number of revolutions:
//   p(t) = c + r (cos(s / r), sin(s / r)),  v = s' t_hat,  a = s'' t_hat - (s'^2 / r) n_hat.

#include <Eigen/Core>

namespace plumbline::experiments {

struct CircleSample {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();  ///< [m]
  Eigen::Vector2d v = Eigen::Vector2d::Zero();  ///< [m/s]
  Eigen::Vector2d a = Eigen::Vector2d::Zero();  ///< [m/s^2]
};

class CircleTrajectory {
 public:
  /// Requires v_max^2 / radius < a_max.
  CircleTrajectory(const Eigen::Vector2d& center, double radius, double v_max, double a_max, double revolutions);

  CircleSample at(double t) const;
  double duration() const { return t_accel_ * 2.0 + t_cruise_; }
  /// The circle's start point (t <= 0).
  Eigen::Vector2d start() const { return at(0.0).p; }

 private:
  Eigen::Vector2d center_;
  double radius_, v_max_, a_t_;
  double t_accel_, t_cruise_, length_;
};

}  // namespace plumbline::experiments
