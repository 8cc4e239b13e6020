#pragma once
// WallClockPacer: keeps a simulation's sensor time at `speed` times the wall clock (speed 1 is real
// time). wait_until(t) sleeps until the wall instant that belongs to sensor time t. A simulation that
// falls more than `max_lag` behind (a loaded machine) is re-anchored instead of racing to catch up, so
// the robot never bursts seconds of samples at once; lag_events() counts those.
//
// A precise wait (the steps whose samples the service's loop is paced by) is a hybrid one
// (drivers/realtime/hybrid_wait.hpp): asleep until `spin_margin` before the instant, then spinning, so
// the kernel's wake-up latency does not delay the publication. Its lateness (the instant the wait
// returned minus the one it waited for) is kept over the last kWindow precise waits.

#include <algorithm>
#include <array>
#include <chrono>
#include <cstdint>
#include <stdexcept>

#include "core/common/time.hpp"
#include "drivers/realtime/hybrid_wait.hpp"

namespace plumbline::drivers::sim_host {

/// Lateness of the precise waits [ms].
struct PacerLateness {
  std::size_t waits = 0;  ///< precise waits the figures are over
  double p50_ms = 0.0;
  double p99_ms = 0.0;
  double max_ms = 0.0;
};

class WallClockPacer {
 public:
  using Clock = std::chrono::steady_clock;
  static constexpr std::size_t kWindow = 8192;

  explicit WallClockPacer(double speed, std::chrono::milliseconds max_lag = std::chrono::milliseconds(250),
                          std::chrono::nanoseconds spin_margin = std::chrono::nanoseconds(0))
      : speed_(speed), max_lag_(max_lag), spin_margin_(spin_margin) {
    if (!(speed > 0.0)) throw std::invalid_argument("the speed factor must be positive");
    if (spin_margin.count() < 0) throw std::invalid_argument("the spin margin must not be negative");
  }

  /// Anchors sensor time `t_ns` at the wall clock's now.
  void start(TimeNs t_ns) {
    anchor_wall_ = Clock::now();
    anchor_sim_ = t_ns;
  }

  /// Waits until the wall instant of sensor time `t_ns`; `precise`: a hybrid wait with the spin margin.
  void wait_until(TimeNs t_ns, bool precise = false) {
    const auto due = wall_at(t_ns);
    const auto now = Clock::now();
    if (now > due + max_lag_) {
      ++lag_events_;
      last_lag_ = std::chrono::duration<double>(now - due).count();
      anchor_wall_ = now;
      anchor_sim_ = t_ns;
      return;
    }
    if (!precise) {
      if (due > now) sleep_until(due);
      return;
    }
    const auto returned = hybrid_wait_until(due, spin_margin_);
    lateness_ns_[next_ % kWindow] = std::chrono::duration_cast<std::chrono::nanoseconds>(returned - due).count();
    ++next_;
  }

  double speed() const { return speed_; }
  std::chrono::nanoseconds spin_margin() const { return spin_margin_; }
  std::uint64_t lag_events() const { return lag_events_; }
  /// How far behind the wall clock the robot was at the last lag event [s].
  double last_lag_seconds() const { return last_lag_; }

  /// The lateness of the last kWindow precise waits (a precise wait that found its instant passed
  /// counts how late it was).
  PacerLateness lateness() const {
    PacerLateness l;
    l.waits = static_cast<std::size_t>(std::min<std::uint64_t>(next_, kWindow));
    if (l.waits == 0) return l;
    std::array<std::int64_t, kWindow> v{};
    std::copy_n(lateness_ns_.begin(), l.waits, v.begin());
    const auto end = v.begin() + static_cast<std::ptrdiff_t>(l.waits);
    const auto at = [&](double q) {
      const auto k = v.begin() + static_cast<std::ptrdiff_t>(q * static_cast<double>(l.waits - 1));
      std::nth_element(v.begin(), k, end);
      return static_cast<double>(*k) * 1e-6;
    };
    l.p50_ms = at(0.5);
    l.p99_ms = at(0.99);
    l.max_ms = static_cast<double>(*std::max_element(v.begin(), end)) * 1e-6;
    return l;
  }

 private:
  Clock::time_point wall_at(TimeNs t_ns) const {
    const double wall_ns = static_cast<double>(t_ns - anchor_sim_) / speed_;
    return anchor_wall_ + std::chrono::nanoseconds(static_cast<std::int64_t>(wall_ns));
  }

  double speed_;
  std::chrono::milliseconds max_lag_;
  std::chrono::nanoseconds spin_margin_;
  Clock::time_point anchor_wall_ = Clock::now();
  TimeNs anchor_sim_ = 0;
  std::uint64_t lag_events_ = 0;
  double last_lag_ = 0.0;
  std::array<std::int64_t, kWindow> lateness_ns_{};
  std::uint64_t next_ = 0;
};

}  // namespace plumbline::drivers::sim_host
