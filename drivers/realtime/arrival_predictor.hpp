#pragma once
// ArrivalPredictor: when the next sample of a periodic stream should arrive on the steady clock, for a
// thread that sleeps until shortly before it and then polls (drivers/realtime/hybrid_wait.hpp) instead
// of being woken by the sample. The stream's samples carry their sensor time; arrivals are stamped here.
//
// The wall time per sensor time (1 / the robot's speed factor, which the service is not told) is the
// median of the ratios over pairs of arrivals kBaseline samples apart (0.16 s at 200 Hz: a delivery
// jitter of 0.4 ms moves one ratio by 0.25 %, the median much less), robust to late samples. The
// prediction is the earliest of the last kRecent arrivals carried forward by that ratio: a sample that
// came late does not make the next prediction late, so the poller is spinning before the next one
// arrives whenever its delivery is no faster than the fastest recent one by more than the spin margin.
// Fixed arrays: no allocation, for the control thread.

#include <algorithm>
#include <array>
#include <chrono>
#include <cstddef>
#include <optional>

#include "core/common/time.hpp"

namespace plumbline::drivers {

class ArrivalPredictor {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::size_t kBaseline = 32;
  static constexpr std::size_t kHistory = 2 * kBaseline;
  static constexpr std::size_t kRecent = 4;
  /// Arrivals needed before a prediction: kMinPairs ratios.
  static constexpr std::size_t kMinPairs = 16;

  /// A sample stamped `t_ns` (sensor time, increasing) arrived at `at`. A stamp not newer than the last
  /// one is ignored; a stamp gap of more than `max_gap_ns` (a dropout, a robot restarted) starts over.
  void add(TimeNs t_ns, Clock::time_point at, TimeNs max_gap_ns) {
    if (count_ > 0) {
      const TimeNs dt = t_ns - newest().t_ns;
      if (dt <= 0) return;
      if (dt > max_gap_ns) clear();
    }
    history_[next_] = {t_ns, at};
    next_ = (next_ + 1) % kHistory;
    if (count_ < kHistory) ++count_;
  }

  /// The earliest expected arrival of the sample stamped `t_ns`; none until kBaseline + kMinPairs
  /// arrivals are known (0.24 s at 200 Hz), or when the wall clock does not advance with sensor time.
  std::optional<Clock::time_point> expected(TimeNs t_ns) const {
    if (count_ < kBaseline + kMinPairs) return std::nullopt;
    std::array<double, kHistory> ratios{};
    std::size_t n = 0;
    for (std::size_t i = 0; i + kBaseline < count_; ++i) {
      const Arrival& a = back(count_ - 1 - i);
      const Arrival& b = back(count_ - 1 - i - kBaseline);
      const auto dwall = std::chrono::duration_cast<std::chrono::nanoseconds>(b.at - a.at).count();
      ratios[n++] = static_cast<double>(dwall) / static_cast<double>(b.t_ns - a.t_ns);
    }
    const auto mid = ratios.begin() + static_cast<std::ptrdiff_t>(n / 2);
    std::nth_element(ratios.begin(), mid, ratios.begin() + static_cast<std::ptrdiff_t>(n));
    const double ratio = *mid;
    if (!(ratio > 0.0)) return std::nullopt;
    std::optional<Clock::time_point> best;
    for (std::size_t i = 0; i < kRecent; ++i) {
      const Arrival& a = back(i);
      const auto ahead =
          std::chrono::nanoseconds(static_cast<std::int64_t>(ratio * static_cast<double>(t_ns - a.t_ns)));
      const Clock::time_point p = a.at + std::chrono::duration_cast<Clock::duration>(ahead);
      if (!best || p < *best) best = p;
    }
    return best;
  }

  void clear() {
    count_ = 0;
    next_ = 0;
  }

 private:
  struct Arrival {
    TimeNs t_ns = 0;
    Clock::time_point at{};
  };
  /// The arrival `i` before the newest (0: the newest); i < count_.
  const Arrival& back(std::size_t i) const { return history_[(next_ + kHistory - 1 - i) % kHistory]; }
  const Arrival& newest() const { return back(0); }

  std::array<Arrival, kHistory> history_{};
  std::size_t next_ = 0;
  std::size_t count_ = 0;
};

}  // namespace plumbline::drivers
