// WallClockPacer: sensor time paced to the wall clock; the precise (hybrid) waits never return before
// their instant and their lateness is kept; a bad speed or a negative margin is refused.
#include "drivers/sim_host/wall_clock_pacer.hpp"

#include <gtest/gtest.h>

namespace plumbline::drivers::sim_host {
namespace {

using namespace std::chrono_literals;
using Clock = WallClockPacer::Clock;

TEST(WallClockPacer, PreciseWaitsReachTheirInstantAndCountTheirLateness) {
  WallClockPacer pacer(1.0, 250ms, 300us);
  const auto start = Clock::now();
  pacer.start(0);
  for (int k = 1; k <= 40; ++k) {
    const TimeNs t = k * kNsPerMillisecond;
    pacer.wait_until(t, k % 5 == 0);  // every fifth step precisely, as the IMU's at 200 Hz of 1 kHz
    EXPECT_GE(Clock::now() - start, std::chrono::nanoseconds(t)) << k;
  }
  const PacerLateness l = pacer.lateness();
  EXPECT_EQ(l.waits, 8u);
  EXPECT_GE(l.p50_ms, 0.0);
  EXPECT_LE(l.p50_ms, l.p99_ms);
  EXPECT_LE(l.p99_ms, l.max_ms);
  EXPECT_LT(l.max_ms, 250.0);
}

TEST(WallClockPacer, AtTwiceTheSpeedSensorTimeRunsTwiceAsFast) {
  WallClockPacer pacer(2.0, 250ms, 0ns);
  const auto start = Clock::now();
  pacer.start(0);
  pacer.wait_until(40 * kNsPerMillisecond, true);
  const auto waited = Clock::now() - start;
  EXPECT_GE(waited, 20ms);
  EXPECT_LT(waited, 40ms + 250ms);  // not the sensor time's 40 ms; a loaded machine may add some
}

TEST(WallClockPacer, NoPreciseWaitNoLateness) {
  WallClockPacer pacer(1.0);
  pacer.start(0);
  pacer.wait_until(kNsPerMillisecond);
  EXPECT_EQ(pacer.lateness().waits, 0u);
}

TEST(WallClockPacer, BadSpeedOrMarginRefused) {
  EXPECT_THROW(WallClockPacer(0.0), std::invalid_argument);
  EXPECT_THROW(WallClockPacer(1.0, 250ms, -1ns), std::invalid_argument);
}

}  // namespace
}  // namespace plumbline::drivers::sim_host
