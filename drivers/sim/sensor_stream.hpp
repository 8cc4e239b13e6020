#pragma once
// Timing of one sensor stream: when samples are acquired (nominal rate with jittered intervals), when
// it delivers nothing (scripted dropout windows and random dropouts), and when an acquired sample
// becomes available (constant latency). Samples wait in a bounded delay line until then.

#include <cstddef>
#include <deque>
#include <vector>

#include "core/common/time.hpp"
#include "drivers/sim/random.hpp"
#include "drivers/sim/sensor_params.hpp"

namespace plumbline::drivers::sim {

class StreamClock {
 public:
  StreamClock(const StreamTiming& timing, std::uint64_t seed, int stream_index)
      : timing_(timing), random_(seed + 7919ULL * static_cast<std::uint64_t>(stream_index), RandomStream::kTiming) {
    for (const DropoutWindow& w : timing_.dropouts) windows_.push_back({from_seconds(w.start), from_seconds(w.end)});
    next_ = timing_.rate_hz > 0.0 ? interval() : -1;
    schedule_random_dropout(0);
  }

  /// True when an acquisition slot falls at `now` (call once per step, in order), dropped out or not.
  bool slot(TimeNs now) {
    if (next_ < 0 || now < next_) return false;
    while (next_ <= now) next_ += interval();
    return true;
  }
  /// True when a sample is acquired and delivered at `now`: a slot outside every dropout.
  bool due(TimeNs now) { return slot(now) && !in_dropout(now); }

  bool in_dropout(TimeNs t) {
    for (const auto& w : windows_) {
      if (t >= w.first && t < w.second) return true;
    }
    while (random_end_ >= 0 && t >= random_end_) schedule_random_dropout(random_end_);
    return random_start_ >= 0 && t >= random_start_ && t < random_end_;
  }

  TimeNs latency() const { return from_seconds(timing_.latency); }
  double nominal_period() const { return 1.0 / timing_.rate_hz; }

 private:
  TimeNs interval() {
    const double j = timing_.jitter > 0.0 ? random_.uniform(-timing_.jitter, timing_.jitter) : 0.0;
    return from_seconds((1.0 + j) / timing_.rate_hz);
  }
  void schedule_random_dropout(TimeNs after) {
    if (timing_.random_dropout_rate <= 0.0) {
      random_start_ = random_end_ = -1;
      return;
    }
    random_start_ = after + from_seconds(random_.exponential(1.0 / timing_.random_dropout_rate));
    random_end_ = random_start_ + from_seconds(random_.exponential(timing_.random_dropout_mean));
  }

  StreamTiming timing_;
  Random random_;
  std::vector<std::pair<TimeNs, TimeNs>> windows_;
  TimeNs next_ = -1;
  TimeNs random_start_ = -1;
  TimeNs random_end_ = -1;
};

/// Samples in flight between acquisition and availability; bounded (oldest dropped beyond capacity).
template <typename Sample>
class DelayLine {
 public:
  explicit DelayLine(std::size_t capacity = 256) : capacity_(capacity) {}

  void push(TimeNs available_at, const Sample& sample) {
    if (queue_.size() >= capacity_) queue_.pop_front();
    queue_.push_back({available_at, sample});
  }
  /// Appends every sample available at `now` to `out`, in order.
  void pop_ready(TimeNs now, std::vector<Sample>& out) {
    while (!queue_.empty() && queue_.front().first <= now) {
      out.push_back(queue_.front().second);
      queue_.pop_front();
    }
  }

 private:
  std::size_t capacity_;
  std::deque<std::pair<TimeNs, Sample>> queue_;
};

}  // namespace plumbline::drivers::sim
