#include "service/runtime/sensor_health.hpp"

#include <algorithm>

namespace plumbline::runtime {

void StreamRateCounter::add(TimeNs t_ns) {
  ++received_;
  if (first_ < 0 || t_ns < first_) first_ = t_ns;
  newest_ = std::max(newest_, t_ns);
  if (newest_ - t_ns > kWindowNs) return;  // late beyond the window: counts, but not in the rate
  if (size_ == kCapacity) {  // faster than kCapacity Hz: the oldest goes
    head_ = (head_ + 1) % kCapacity;
    --size_;
  }
  stamps_[(head_ + size_) % kCapacity] = t_ns;
  ++size_;
}

StreamRate StreamRateCounter::at(TimeNs now) {
  // Stamps arrive in order per stream (drivers/robot_interface.hpp), so the oldest are at the head.
  while (size_ > 0 && stamps_[head_] <= now - kWindowNs) {
    head_ = (head_ + 1) % kCapacity;
    --size_;
  }
  StreamRate r;
  r.received = received_;
  r.age_ns = newest_ < 0 ? -1 : std::max<TimeNs>(0, now - newest_);
  if (first_ >= 0 && now - first_ >= kWindowNs) {
    r.rate_hz = static_cast<double>(size_) * (static_cast<double>(kNsPerSecond) / static_cast<double>(kWindowNs));
  } else if (size_ >= 2) {
    const TimeNs span = newest_ - stamps_[head_];
    if (span > 0) r.rate_hz = static_cast<double>(size_ - 1) / to_seconds(span);
  }
  return r;
}

void SensorHealth::add(const drivers::SensorBatch& batch) {
  auto count = [this](SensorStream s, const auto& samples) {
    for (const auto& sample : samples) streams_[static_cast<std::size_t>(s)].add(sample.t_ns);
  };
  count(SensorStream::kImu, batch.imu);
  count(SensorStream::kVio, batch.vio);
  count(SensorStream::kPrism, batch.prism);
  count(SensorStream::kTool, batch.tool);
  count(SensorStream::kDepth, batch.depth);
  count(SensorStream::kWheels, batch.wheels);
  count(SensorStream::kPen, batch.pen);
}

SensorRates SensorHealth::at(TimeNs now) {
  SensorRates rates;
  for (std::size_t i = 0; i < kSensorStreamCount; ++i) rates[i] = streams_[i].at(now);
  return rates;
}

}  // namespace plumbline::runtime
