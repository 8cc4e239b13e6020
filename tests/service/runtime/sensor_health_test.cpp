// SensorHealth: the rate over the last second of sensor time and the age of every stream, from the
// samples of each cycle's batch; a dropout shows as a growing age and a rate that falls to zero.
#include "service/runtime/sensor_health.hpp"

#include <gtest/gtest.h>

namespace plumbline::runtime {
namespace {

constexpr TimeNs kMs = kNsPerMillisecond;

StreamRate of(const SensorRates& r, SensorStream s) { return r[static_cast<std::size_t>(s)]; }

/// Feeds `health` 5 ms cycles from t0 to t1 with IMU at 200 Hz, prism at 15 Hz (until prism_until) and
/// the tool at 60 Hz; returns the time of the last cycle.
TimeNs feed(SensorHealth& health, TimeNs t0, TimeNs t1, TimeNs prism_until) {
  drivers::SensorBatch batch;
  TimeNs t = t0;
  for (; t <= t1; t += 5 * kMs) {
    batch.clear();
    batch.imu.push_back({});
    batch.imu.back().t_ns = t;
    if (t % (200 * kMs / 3) < 5 * kMs && t <= prism_until) {
      batch.prism.push_back({});
      batch.prism.back().t_ns = t - 2 * kMs;
    }
    if (t % (50 * kMs / 3) < 5 * kMs) {
      batch.tool.push_back({});
      batch.tool.back().t_ns = t;
    }
    health.add(batch);
  }
  return t - 5 * kMs;
}

TEST(SensorHealth, CountsTheLastSecondsRateAndTheNewestSamplesAge) {
  SensorHealth health;
  const TimeNs t = feed(health, 0, 3 * kNsPerSecond, 10 * kNsPerSecond);
  const SensorRates r = health.at(t);
  EXPECT_NEAR(of(r, SensorStream::kImu).rate_hz, 200.0, 1.0);
  EXPECT_NEAR(of(r, SensorStream::kPrism).rate_hz, 15.0, 1.0);
  EXPECT_NEAR(of(r, SensorStream::kTool).rate_hz, 60.0, 1.0);
  EXPECT_EQ(of(r, SensorStream::kImu).age_ns, 0);
  EXPECT_LT(of(r, SensorStream::kPrism).age_ns, 80 * kMs);
  EXPECT_EQ(of(r, SensorStream::kImu).received, 601);
  // Never seen: no age, no rate.
  EXPECT_EQ(of(r, SensorStream::kDepth).age_ns, -1);
  EXPECT_EQ(of(r, SensorStream::kDepth).rate_hz, 0.0);
  EXPECT_EQ(of(r, SensorStream::kPen).received, 0);
}

TEST(SensorHealth, ADropoutsRateFallsToZeroWithinASecondAndItsAgeGrows) {
  SensorHealth health;
  TimeNs t = feed(health, 0, 2 * kNsPerSecond, 2 * kNsPerSecond);
  EXPECT_NEAR(of(health.at(t), SensorStream::kPrism).rate_hz, 15.0, 1.0);
  t = feed(health, t + 5 * kMs, t + 500 * kMs, 0);  // the prism is lost
  StreamRate prism = of(health.at(t), SensorStream::kPrism);
  EXPECT_GT(prism.age_ns, 450 * kMs);
  EXPECT_LT(prism.rate_hz, 9.0);
  t = feed(health, t + 5 * kMs, t + 600 * kMs, 0);
  prism = of(health.at(t), SensorStream::kPrism);
  EXPECT_EQ(prism.rate_hz, 0.0);
  EXPECT_GT(prism.age_ns, kNsPerSecond);
  EXPECT_NEAR(of(health.at(t), SensorStream::kImu).rate_hz, 200.0, 1.0) << "the others go on";
}

TEST(SensorHealth, AStreamWatchedForLessThanASecondShowsItsRateNotAFalseDropout) {
  SensorHealth health;
  const TimeNs start = 50 * kNsPerSecond;  // a new mission's runtime, long after the robot started
  const TimeNs t = feed(health, start, start + 200 * kMs, start + 10 * kNsPerSecond);
  const SensorRates r = health.at(t);
  EXPECT_NEAR(of(r, SensorStream::kImu).rate_hz, 200.0, 5.0);
  EXPECT_NEAR(of(r, SensorStream::kTool).rate_hz, 60.0, 5.0);
}

TEST(SensorHealth, AStreamFasterThanTheRingReadsItsCapacity) {
  StreamRateCounter c;
  for (TimeNs t = 0; t <= 2 * kNsPerSecond; t += kMs / 2) c.add(t);  // 2 kHz
  const StreamRate r = c.at(2 * kNsPerSecond);
  EXPECT_EQ(r.rate_hz, static_cast<double>(StreamRateCounter::kCapacity));
  EXPECT_EQ(r.received, 4001);
}

}  // namespace
}  // namespace plumbline::runtime
