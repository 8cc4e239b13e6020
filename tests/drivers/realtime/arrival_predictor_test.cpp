// ArrivalPredictor: the next sample's earliest expected arrival from a periodic stream's stamps and
// arrival times, at any speed factor; a late sample does not make the next prediction late; a gap in
// the stamps starts over.
#include "drivers/realtime/arrival_predictor.hpp"

#include <random>

#include <gtest/gtest.h>

namespace plumbline::drivers {
namespace {

using Clock = ArrivalPredictor::Clock;
using namespace std::chrono_literals;
constexpr TimeNs kPeriod = 5 * kNsPerMillisecond;
constexpr TimeNs kMaxGap = 10 * kPeriod;

Clock::time_point at_ns(std::int64_t ns) { return Clock::time_point(std::chrono::nanoseconds(ns)); }

TEST(ArrivalPredictor, NoPredictionUntilEnoughSamples) {
  ArrivalPredictor p;
  constexpr int kNeeded = ArrivalPredictor::kBaseline + ArrivalPredictor::kMinPairs;
  for (int k = 0; k < kNeeded; ++k) {
    EXPECT_FALSE(p.expected(k * kPeriod).has_value()) << k;
    p.add(k * kPeriod, at_ns(1'000'000'000 + k * kPeriod), kMaxGap);
  }
  EXPECT_TRUE(p.expected(kNeeded * kPeriod).has_value());
}

TEST(ArrivalPredictor, ARegularStreamAtAnySpeed) {
  for (const double speed : {1.0, 2.0, 0.5, 10.0}) {
    ArrivalPredictor p;
    const std::int64_t offset = 123'456'789;
    for (int k = 0; k < 100; ++k) {
      p.add(k * kPeriod, at_ns(offset + static_cast<std::int64_t>(k * kPeriod / speed)), kMaxGap);
    }
    const auto e = p.expected(100 * kPeriod);
    ASSERT_TRUE(e.has_value());
    const auto truth = at_ns(offset + static_cast<std::int64_t>(100 * kPeriod / speed));
    EXPECT_LT(std::chrono::abs(*e - truth), 1us) << "speed " << speed;
  }
}

TEST(ArrivalPredictor, ALateSampleDoesNotDelayTheNextPrediction) {
  ArrivalPredictor p;
  const std::int64_t offset = 5'000'000'000;
  for (int k = 0; k < 50; ++k) p.add(k * kPeriod, at_ns(offset + k * kPeriod + 40'000), kMaxGap);
  p.add(50 * kPeriod, at_ns(offset + 50 * kPeriod + 1'500'000), kMaxGap);  // 1.5 ms late
  const auto e = p.expected(51 * kPeriod);
  ASSERT_TRUE(e.has_value());
  EXPECT_LT(std::chrono::abs(*e - at_ns(offset + 51 * kPeriod + 40'000)), 1us);
}

TEST(ArrivalPredictor, TheEarliestOfJitteredArrivals) {
  // Delivery latency 50 to 400 us: the prediction is never later than the fastest recent delivery
  // carried forward, so a poller that starts a margin before it is running when the sample comes.
  std::mt19937 rng(7);
  std::uniform_int_distribution<std::int64_t> latency(50'000, 400'000);
  ArrivalPredictor p;
  int early = 0;
  for (int k = 0; k < 2000; ++k) {
    const std::int64_t arrival = 1'000'000'000 + k * kPeriod + latency(rng);
    if (const auto e = p.expected(k * kPeriod)) {
      EXPECT_LE(*e, at_ns(arrival + 400'000 - 50'000 + 30'000)) << k;  // never late beyond the spread
      if (*e <= at_ns(arrival)) ++early;
    }
    p.add(k * kPeriod, at_ns(arrival), kMaxGap);
  }
  // The earliest of four: the prediction is later than the arrival only when this delivery is the
  // fastest of five, with probability 1/5 for independent latencies (about 390 of 1950 predictions).
  EXPECT_GT(early, 1450);
}

TEST(ArrivalPredictor, AGapStartsOver) {
  ArrivalPredictor p;
  for (int k = 0; k < 80; ++k) p.add(k * kPeriod, at_ns(k * kPeriod), kMaxGap);
  ASSERT_TRUE(p.expected(80 * kPeriod).has_value());
  p.add(100 * kPeriod, at_ns(7'000'000'000), kMaxGap);  // 60 periods later: a dropout or a restart
  EXPECT_FALSE(p.expected(101 * kPeriod).has_value());
}

TEST(ArrivalPredictor, OldStampsAreIgnored) {
  ArrivalPredictor p;
  for (int k = 0; k < 80; ++k) p.add(k * kPeriod, at_ns(k * kPeriod), kMaxGap);
  p.add(10 * kPeriod, at_ns(79 * kPeriod + 1'000'000), kMaxGap);  // a stale sample delivered late
  const auto e = p.expected(80 * kPeriod);
  ASSERT_TRUE(e.has_value());
  EXPECT_LT(std::chrono::abs(*e - at_ns(80 * kPeriod)), 1us);
}

}  // namespace
}  // namespace plumbline::drivers
