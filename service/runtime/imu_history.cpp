#include "service/runtime/imu_history.hpp"

#include <algorithm>

namespace plumbline::runtime {

ImuHistory::ImuHistory(std::size_t capacity, double gravity)
    : ring_(std::max<std::size_t>(capacity, 2)), gravity_(gravity) {}

void ImuHistory::push(const ImuSample& sample) {
  if (size_ > 0 && sample.t_ns <= newest().t_ns) return;
  ring_[head_] = sample;
  head_ = (head_ + 1) % ring_.size();
  size_ = std::min(size_ + 1, ring_.size());
}

bool ImuHistory::propagate_to_newest(estimation::NavState& nav) const {
  if (size_ == 0 || newest().t_ns <= nav.t_ns) return true;
  if (at(0).t_ns > nav.t_ns) return false;
  // The sample at or before the state's stamp, then each sample held until the next one.
  std::size_t k = size_ - 1;
  while (k > 0 && at(k).t_ns > nav.t_ns) --k;
  estimation::NavState x = nav;
  for (; k + 1 < size_; ++k) {
    const TimeNs start = std::max(x.t_ns, at(k).t_ns);
    const TimeNs end = at(k + 1).t_ns;
    if (end > start) {
      x = estimation::propagate(x, at(k).accel_I, at(k).gyro_I, to_seconds(end - start), gravity_);
      x.t_ns = end;
    }
  }
  nav = x;
  return true;
}

}  // namespace plumbline::runtime
