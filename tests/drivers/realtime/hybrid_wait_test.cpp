// The hybrid wait: it returns at or after its deadline and never before, whatever the margin; with a
// margin of 0 it sleeps only (the thread's CPU time stays near zero); the poll starts no earlier than the
// margin before the expected instant and gives up at its bound.
#include "drivers/realtime/hybrid_wait.hpp"

#include <ctime>

#include <gtest/gtest.h>

namespace plumbline::drivers {
namespace {

using namespace std::chrono_literals;

std::chrono::nanoseconds thread_cpu_time() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return std::chrono::seconds(ts.tv_sec) + std::chrono::nanoseconds(ts.tv_nsec);
}

TEST(HybridWait, ReturnsAtOrAfterTheDeadlineNeverBefore) {
  for (const std::chrono::nanoseconds margin : {0ns, 1ns, 50000ns, 300000ns, 2000000ns, 10000000ns}) {
    for (int i = 0; i < 40; ++i) {
      const auto deadline = SteadyClock::now() + std::chrono::microseconds(100 + 97 * i);
      const auto returned = hybrid_wait_until(deadline, margin);
      const auto after = SteadyClock::now();
      EXPECT_GE(returned, deadline) << "margin " << margin.count() << " ns, wait " << i;
      EXPECT_GE(after, deadline) << "margin " << margin.count() << " ns, wait " << i;
      EXPECT_LE(returned, after);
    }
  }
}

TEST(HybridWait, APassedDeadlineReturnsAtOnce) {
  const auto deadline = SteadyClock::now() - 1ms;
  const auto returned = hybrid_wait_until(deadline, 300us);
  EXPECT_GE(returned, deadline);
  EXPECT_LT(returned - deadline, 1s);
}

TEST(HybridWait, MarginZeroSleepsOnly) {
  // 20 waits of 10 ms: a spinning wait would burn about 200 ms of CPU, a sleeping one well under 20.
  const auto cpu_before = thread_cpu_time();
  for (int i = 0; i < 20; ++i) hybrid_wait_until(SteadyClock::now() + 10ms, 0ns);
  EXPECT_LT(thread_cpu_time() - cpu_before, 20ms);
}

TEST(HybridWait, TheMarginIsSpentSpinning) {
  // The other side of the previous test: with a 5 ms margin of each 10 ms wait, the thread runs about
  // half the time (on a loaded machine it may be preempted while it spins, so only a quarter is asked).
  const auto cpu_before = thread_cpu_time();
  for (int i = 0; i < 20; ++i) hybrid_wait_until(SteadyClock::now() + 10ms, 5ms);
  EXPECT_GT(thread_cpu_time() - cpu_before, 25ms);
}

TEST(HybridWait, SleepUntilNeverReturnsEarly) {
  for (int i = 0; i < 50; ++i) {
    const auto t = SteadyClock::now() + std::chrono::microseconds(50 + 131 * i);
    sleep_until(t);
    EXPECT_GE(SteadyClock::now(), t);
  }
}

// The sleep before the margin can end late (on the development VM a wake-up from an idle CPU was late by
// up to 8 ms, docs/api.md "Idle polling"), and then there is nothing left to spin for: of five tries with
// a 3 ms margin, at least one must have polled before the expected instant, none earlier than the margin.
// (The previous version also failed under ctest -j2 when the bound expected + margin passed while the
// thread was preempted.)
TEST(HybridPoll, PollsNoEarlierThanTheMarginBeforeTheExpectedInstant) {
  const auto margin = 3ms;
  int spun = 0;
  for (int trial = 0; trial < 5; ++trial) {
    const auto expected = SteadyClock::now() + 5ms;
    SteadyClock::time_point first_poll{};
    int polls = 0;
    // Given up only far beyond: a test thread preempted across a short bound would give up unseen.
    const bool ready = hybrid_poll_until(expected, expected + 1s, margin, [&] {
      if (polls++ == 0) first_poll = SteadyClock::now();
      return SteadyClock::now() >= expected;  // the event comes when it was expected
    });
    EXPECT_TRUE(ready);
    EXPECT_GE(first_poll, expected - margin);
    EXPECT_GE(SteadyClock::now(), expected);
    if (first_poll < expected) ++spun;  // it polled while spinning, not once after a sleep
  }
  EXPECT_GE(spun, 1);
}

TEST(HybridPoll, GivesUpAtItsBoundWhenTheEventDoesNotCome) {
  const auto expected = SteadyClock::now() + 2ms;
  const auto give_up = expected + 500us;
  const bool ready = hybrid_poll_until(expected, give_up, 500us, [] { return false; });
  EXPECT_FALSE(ready);
  EXPECT_GE(SteadyClock::now(), give_up);
}

TEST(HybridPoll, MarginZeroPollsOnceAfterTheSleep) {
  const auto expected = SteadyClock::now() + 2ms;
  int polls = 0;
  SteadyClock::time_point first_poll{};
  const bool ready = hybrid_poll_until(expected, expected + 1s, 0ns, [&] {
    if (polls++ == 0) first_poll = SteadyClock::now();
    return false;
  });
  EXPECT_FALSE(ready);
  EXPECT_EQ(polls, 1);
  EXPECT_GE(first_poll, expected);
  EXPECT_LT(SteadyClock::now() - expected, 500ms);  // did not spin on to give_up
}

TEST(HybridPoll, AnEventAlreadyThereIsTakenWithoutWaiting) {
  const auto start = SteadyClock::now();
  const bool ready = hybrid_poll_until(start - 1ms, start + 1ms, 300us, [] { return true; });
  EXPECT_TRUE(ready);
  EXPECT_LT(SteadyClock::now() - start, 100ms);
}

}  // namespace
}  // namespace plumbline::drivers
