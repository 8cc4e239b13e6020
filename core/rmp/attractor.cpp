#include "core/rmp/attractor.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

namespace plumbline::rmp {

double softplus(double y) {
  if (std::abs(y) < 1e-2) {
    // Near zero (the policies' usual case: 2 c |z| is small close to the target) the Maclaurin series
    // ln 2 + y/2 + y^2/8 - y^4/192 + y^6/2880, whose next term (17 y^8 / 645120 < 3e-21) is below double
    // precision: exact, and cheaper than exp and log1p.
    const double y2 = y * y;
    return std::log(2.0) + 0.5 * y + y2 * (1.0 / 8.0 + y2 * (-1.0 / 192.0 + y2 * (1.0 / 2880.0)));
  }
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
