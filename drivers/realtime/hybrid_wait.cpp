#include "drivers/realtime/hybrid_wait.hpp"

#include <cerrno>
#include <ctime>
#include <thread>
#include <type_traits>

namespace plumbline::drivers {

void sleep_until(SteadyClock::time_point t) {
#if defined(__linux__)
  // libstdc++'s steady_clock is CLOCK_MONOTONIC: an absolute sleep on it cannot end before t.
  static_assert(std::is_same_v<SteadyClock::duration, std::chrono::nanoseconds>, "steady_clock counts ns");
  const auto ns = t.time_since_epoch().count();
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(ns % 1'000'000'000);
  while (::clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) == EINTR) {
  }
#else
  std::this_thread::sleep_until(t);
#endif
}

SteadyClock::time_point hybrid_wait_until(SteadyClock::time_point deadline,
                                          std::chrono::nanoseconds spin_margin) {
  auto now = SteadyClock::now();
  if (now >= deadline) return now;
  if (spin_margin.count() > 0) {
    if (now < deadline - spin_margin) sleep_until(deadline - spin_margin);
  } else {
    sleep_until(deadline);
  }
  while ((now = SteadyClock::now()) < deadline) cpu_relax();
  return now;
}

}  // namespace plumbline::drivers
