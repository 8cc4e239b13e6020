#pragma once
// Hybrid wait: the user-space remedy for wake-up latency on a kernel without full preemption. A thread
// that must act at a wall-clock instant sleeps (clock_nanosleep, absolute, on CLOCK_MONOTONIC: the
// steady clock) until `spin_margin` before it, then spins with the CPU's pause instruction until the
// instant. The kernel's wake-up latency (measured on the development VM, PREEMPT_DYNAMIC as voluntary:
// cyclictest p99 0.31 ms idle, 1.08 ms with compilers on both cores) is absorbed by the margin as long
// as it is shorter than the margin; the price is the margin's share of a core at every wait, spent
// spinning. A margin of 0 sleeps only.
//
// Used by the mock robot's wall-clock pacer (the instants its sensor samples are published) and by the
// service's control thread (the wait for the robot's next IMU sample, polled instead of waited on).
// Neither function allocates or takes a lock.

#include <chrono>

namespace plumbline::drivers {

using SteadyClock = std::chrono::steady_clock;

/// One pause instruction (x86 `pause`, ARM `yield`): a spinning thread yields the core's pipeline to
/// its sibling hyperthread and saves power, without giving the core up.
inline void cpu_relax() {
#if defined(__x86_64__) || defined(__i386__)
  __builtin_ia32_pause();
#elif defined(__aarch64__) || defined(__arm__)
  asm volatile("yield" ::: "memory");
#endif
}

/// Sleeps on the steady clock until `t` (absolute; a signal does not end it early). Returns at or after
/// `t`, when the kernel wakes the thread.
void sleep_until(SteadyClock::time_point t);

/// Sleeps until `deadline - spin_margin`, then spins until `deadline`. Returns the first steady-clock
/// instant it read at or after `deadline` (never one before it). `spin_margin` <= 0 sleeps only.
SteadyClock::time_point hybrid_wait_until(SteadyClock::time_point deadline,
                                          std::chrono::nanoseconds spin_margin);

/// The wait for an event expected at `expected`: sleeps until `expected - spin_margin` (the sleep also
/// ends early never, so nothing is polled before then), then polls `ready()` between pauses until it
/// returns true or the steady clock passes `give_up`. Returns the last result of ready(). The caller
/// falls back to a blocking wait when it returns false (the event came later than expected, or not at
/// all), so the spin is bounded by `give_up`. `spin_margin` <= 0: one poll after the sleep.
template <typename Ready>
bool hybrid_poll_until(SteadyClock::time_point expected, SteadyClock::time_point give_up,
                       std::chrono::nanoseconds spin_margin, Ready&& ready) {
  const auto wake = spin_margin.count() > 0 ? expected - spin_margin : expected;
  if (SteadyClock::now() < wake) sleep_until(wake);
  if (ready()) return true;
  if (spin_margin.count() <= 0) return false;
  while (SteadyClock::now() < give_up) {
    cpu_relax();
    if (ready()) return true;
  }
  return false;
}

}  // namespace plumbline::drivers
