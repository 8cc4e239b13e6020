#pragma once
// WallClockPacer: keeps a simulation's sensor time at `speed` times the wall clock (speed 1 is real
// time). wait_until(t) sleeps until the wall instant that belongs to sensor time t. A simulation that
// falls more than `max_lag` behind (a loaded machine) is re-anchored instead of racing to catch up, so
// the robot never bursts seconds of samples at once; lag_events() counts those.

#include <chrono>
#include <cstdint>
#include <stdexcept>
#include <thread>

#include "core/common/time.hpp"

namespace plumbline::drivers::sim_host {

class WallClockPacer {
 public:
  using Clock = std::chrono::steady_clock;

  explicit WallClockPacer(double speed, std::chrono::milliseconds max_lag = std::chrono::milliseconds(250))
      : speed_(speed), max_lag_(max_lag) {
    if (!(speed > 0.0)) throw std::invalid_argument("the speed factor must be positive");
  }

  /// Anchors sensor time `t_ns` at the wall clock's now.
  void start(TimeNs t_ns) {
    anchor_wall_ = Clock::now();
    anchor_sim_ = t_ns;
  }

  void wait_until(TimeNs t_ns) {
    const auto due = wall_at(t_ns);
    const auto now = Clock::now();
    if (now > due + max_lag_) {
      ++lag_events_;
      last_lag_ = std::chrono::duration<double>(now - due).count();
      anchor_wall_ = now;
      anchor_sim_ = t_ns;
      return;
    }
    if (due > now) std::this_thread::sleep_until(due);
  }

  double speed() const { return speed_; }
  std::uint64_t lag_events() const { return lag_events_; }
  /// How far behind the wall clock the robot was at the last lag event [s].
  double last_lag_seconds() const { return last_lag_; }

 private:
  Clock::time_point wall_at(TimeNs t_ns) const {
    const double wall_ns = static_cast<double>(t_ns - anchor_sim_) / speed_;
    return anchor_wall_ + std::chrono::nanoseconds(static_cast<std::int64_t>(wall_ns));
  }

  double speed_;
  std::chrono::milliseconds max_lag_;
  Clock::time_point anchor_wall_ = Clock::now();
  TimeNs anchor_sim_ = 0;
  std::uint64_t lag_events_ = 0;
  double last_lag_ = 0.0;
};

}  // namespace plumbline::drivers::sim_host
