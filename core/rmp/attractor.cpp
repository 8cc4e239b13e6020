#include "core/rmp/attractor.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace plumbline::rmp {

double softplus(double y) {
  // log(1 + e^y) = max(y, 0) + log1p(e^-|y|): the exponent is never positive.
  return std::max(y, 0.0) + std::log1p(std::exp(-std::abs(y)));
}

double soft_normalization_h(double z, double c) {
  assert(c > 0.0 && "soft-normalization needs c > 0");
  return z + c * softplus(-2.0 * c * z);
}

double attractor_accel(double error, double xdot, const AttractorParams& p) {
  return p.alpha * error / soft_normalization_h(std::abs(error), p.c) - p.beta * xdot;
}

}  // namespace plumbline::rmp
