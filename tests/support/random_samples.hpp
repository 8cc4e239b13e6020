#pragma once
// Seeded samplers for property tests: rotation vectors spread over the whole ball of radius pi, with a
// share of the edge cases that break naive formulas (angles within 1e-8 of zero and of pi).

#include <cmath>
#include <random>

#include <Eigen/Core>

namespace plumbline::testing {

class Sampler {
 public:
  explicit Sampler(unsigned seed) : rng_(seed) {}

  double uniform(double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng_); }
  double normal(double sigma = 1.0) { return std::normal_distribution<double>(0.0, sigma)(rng_); }

  Eigen::Vector3d unit_vector() {
    Eigen::Vector3d v(normal(), normal(), normal());
    return v.normalized();
  }

  /// A rotation vector with angle in [0, max_angle].
  Eigen::Vector3d rotation_vector(double max_angle = M_PI) { return unit_vector() * uniform(0.0, max_angle); }

  /// Sample i of a sweep: every 4th is within 1e-8 of zero, every 4th (offset 1) within 1e-8 of
  /// `max_angle` (pi by default), the rest anywhere in the ball.
  Eigen::Vector3d rotation_vector_with_edge_cases(int i, double max_angle = M_PI) {
    switch (i % 4) {
      case 0:
        return unit_vector() * uniform(0.0, 1e-8);
      case 1:
        return unit_vector() * (max_angle - uniform(0.0, 1e-8));
      default:
        return rotation_vector(max_angle);
    }
  }

  Eigen::Vector3d vector3(double scale) { return Eigen::Vector3d(normal(scale), normal(scale), normal(scale)); }

 private:
  std::mt19937_64 rng_;
};

}  // namespace plumbline::testing
