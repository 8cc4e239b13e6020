// The navigation cycle's results held equal to those recorded from the implementation before its speed
// work (commit 3c4274b; the level reference's angle lead changed since, see the recording): a seeded
// sequence of 90 cycles in three configurations covering every branch the cycle takes
// (navigation_cycle_sequence.hpp). Rewrites that only reorder floating-point operations may
// change the results by rounding; anything else shows here.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "tests/core/control/navigation_cycle_sequence.hpp"

namespace plumbline::control {
namespace {

constexpr std::array<double, static_cast<std::size_t>(testing::kSequenceConfigurations * testing::kSequenceCycles *
                                                      testing::kValuesPerCycle)>
    kRecorded = {
#include "tests/core/control/navigation_cycle_recorded.inc"
};

constexpr std::array<const char*, testing::kValuesPerCycle> kValueNames = {
    "base_accel_O.x", "base_accel_O.y", "base_accel_O.z", "base_accel_O.roll", "base_accel_O.pitch",
    "base_accel_O.yaw", "ee_accel_B.x", "ee_accel_B.y", "ee_accel_B.yaw", "omega[0]", "omega[1]", "omega[2]",
    "ref p.x", "ref p.y", "ref p.z", "ref R(0,0)", "ref R(1,0)", "ref R(2,0)", "ref R(0,1)", "ref R(1,1)",
    "ref R(2,1)", "ref R(0,2)", "ref R(1,2)", "ref R(2,2)", "ref v.x", "ref v.y", "ref v.z", "ee_velocity.x",
    "ee_velocity.y", "ee_velocity.yaw", "ee_navigation sum metric", "ee_navigation sum accel",
    "spring_loading sum metric", "spring_loading sum accel", "depth_servoing sum metric",
    "depth_servoing sum accel", "ee_following sum metric", "ee_following sum accel", "prism_tracking sum metric",
    "prism_tracking sum accel", "base_degenerate", "base_linear_degenerate", "base_angular_degenerate",
    "ee_degenerate", "wheel_limited"};

TEST(NavigationCycleRegression, EveryCycleOfTheRecordedSequenceGivesTheRecordedResults) {
  // PLUMBLINE_RECORD_SEQUENCE=FILE writes the current results in the recording's format (for a change of
  // behaviour, never for a speed rewrite: its results must stay the recorded ones).
  if (const char* path = std::getenv("PLUMBLINE_RECORD_SEQUENCE")) {
    std::FILE* f = std::fopen(path, "w");
    ASSERT_NE(f, nullptr) << path;
    for (int c = 0; c < testing::kSequenceConfigurations; ++c) {
      std::fprintf(f, "// configuration %d\n", c);
      const std::vector<double> values = testing::run_sequence(c);
      for (std::size_t i = 0; i < values.size(); ++i) std::fprintf(f, "%.17g,%s", values[i], i % 5 == 4 ? "\n" : " ");
    }
    std::fclose(f);
  }
  double worst = 0.0;
  for (int c = 0; c < testing::kSequenceConfigurations; ++c) {
    const std::vector<double> values = testing::run_sequence(c);
    ASSERT_EQ(values.size(), static_cast<std::size_t>(testing::kSequenceCycles * testing::kValuesPerCycle));
    for (std::size_t i = 0; i < values.size(); ++i) {
      const double recorded =
          kRecorded[static_cast<std::size_t>(c * testing::kSequenceCycles * testing::kValuesPerCycle) + i];
      // 1e-12 relative to the value's size, at least 1 (rad/s, m/s^2, m): rounding, not a change.
      const double error = std::abs(values[i] - recorded) / std::max(1.0, std::abs(recorded));
      worst = std::max(worst, error);
      EXPECT_LE(error, 1e-12) << "configuration " << c << " cycle "
                              << i / static_cast<std::size_t>(testing::kValuesPerCycle) << " "
                              << kValueNames[i % static_cast<std::size_t>(testing::kValuesPerCycle)] << ": "
                              << values[i] << " recorded " << recorded;
    }
  }
  RecordProperty("worst_relative_error", std::to_string(worst));
  std::printf("worst relative error against the recording: %.3g\n", worst);
}

TEST(NavigationCycleRegression, TheSequenceCoversWheelLimitsAndDegenerateSums) {
  // The recording is only a check where the sequence reaches: it does (wheel limit, each degenerate part).
  std::array<int, 5> seen{};
  for (int c = 0; c < testing::kSequenceConfigurations; ++c) {
    const std::vector<double> values = testing::run_sequence(c);
    for (int n = 0; n < testing::kSequenceCycles; ++n) {
      for (int f = 0; f < 5; ++f) {
        seen[static_cast<std::size_t>(f)] +=
            values[static_cast<std::size_t>(n * testing::kValuesPerCycle + 40 + f)] == 1.0 ? 1 : 0;
      }
    }
  }
  for (int f = 0; f < 5; ++f) {
    EXPECT_GT(seen[static_cast<std::size_t>(f)], 0) << kValueNames[static_cast<std::size_t>(40 + f)];
  }
}

}  // namespace
}  // namespace plumbline::control
