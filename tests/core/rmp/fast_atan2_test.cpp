// fast_atan2 (prism tracking's fallback angle) against std::atan2.
#include "core/rmp/fast_atan2.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace plumbline::rmp {
namespace {

TEST(FastAtan2, IsWithinOneUlpOfStdAtan2InEveryOctant) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  double worst_abs = 0.0, worst_rel = 0.0;
  for (int i = 0; i < 1'000'000; ++i) {
    const double scale = std::pow(10.0, 6.0 * unit(rng));  // ratios over twelve decades
    double y = unit(rng) * (i % 3 == 0 ? scale : 1.0);
    double x = unit(rng) * (i % 3 == 1 ? scale : 1.0);
    if (i % 7 == 0) x = y * (1.0 + 1e-9 * unit(rng));  // near the diagonals, where the reduction switches
    if (i % 11 == 0) x = -y;
    const double expected = std::atan2(y, x);
    const double error = std::abs(fast_atan2(y, x) - expected);
    worst_abs = std::max(worst_abs, error);
    if (expected != 0.0) worst_rel = std::max(worst_rel, error / std::abs(expected));
  }
  EXPECT_LE(worst_abs, 4.5e-16);  // one ulp at pi
  EXPECT_LE(worst_rel, 2.5e-16);
}

TEST(FastAtan2, GivesTheAxesAndDiagonalsExactly) {
  for (const double x : {-2.0, -1.0, -0.5, 0.0, 0.5, 1.0, 2.0}) {
    for (const double y : {-2.0, -1.0, -0.5, 0.5, 1.0, 2.0}) {
      EXPECT_NEAR(fast_atan2(y, x), std::atan2(y, x), 4.5e-16) << y << ", " << x;
    }
  }
  EXPECT_EQ(fast_atan2(0.0, 1.0), 0.0);
  EXPECT_EQ(fast_atan2(0.0, -1.0), std::atan2(0.0, -1.0));
  EXPECT_EQ(fast_atan2(1.0, 0.0), std::atan2(1.0, 0.0));
  EXPECT_EQ(fast_atan2(-1.0, 0.0), std::atan2(-1.0, 0.0));
  EXPECT_EQ(fast_atan2(1.0, 1.0), std::atan2(1.0, 1.0));
  EXPECT_EQ(fast_atan2(0.0, 0.0), 0.0);
}

}  // namespace
}  // namespace plumbline::rmp
