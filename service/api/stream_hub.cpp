#include "service/api/stream_hub.hpp"

#include <algorithm>

#include "service/api/api_error.hpp"

namespace plumbline::service {

void StreamHub::publish_status(nlohmann::json status, bool urgent) {
  status["op"] = "status";
  auto text = std::make_shared<const std::string>(dump_json(status));
  {
    std::lock_guard lock(mutex_);
    latest_status_ = text;
  }
  fan_out(StreamKind::kStatus, text, urgent);
}

void StreamHub::publish_telemetry(nlohmann::json telemetry) {
  telemetry["op"] = "telemetry";
  auto text = std::make_shared<const std::string>(dump_json(telemetry));
  {
    std::lock_guard lock(mutex_);
    latest_telemetry_ = text;
  }
  fan_out(StreamKind::kTelemetry, text);
}

void StreamHub::publish_event(nlohmann::json event) {
  std::lock_guard order(event_order_mutex_);
  {
    std::lock_guard lock(mutex_);
    event["seq"] = ++event_seq_;
  }
  event["op"] = "event";
  fan_out(StreamKind::kEvents, std::make_shared<const std::string>(dump_json(event)));
}

SharedText StreamHub::latest_status() const {
  std::lock_guard lock(mutex_);
  return latest_status_;
}

SharedText StreamHub::latest_telemetry() const {
  std::lock_guard lock(mutex_);
  return latest_telemetry_;
}

void StreamHub::add(const std::shared_ptr<StreamSubscriber>& subscriber) {
  std::lock_guard lock(mutex_);
  subscribers_.push_back(subscriber);
}

void StreamHub::remove(const StreamSubscriber* subscriber) {
  std::lock_guard lock(mutex_);
  std::erase_if(subscribers_, [&](const std::weak_ptr<StreamSubscriber>& w) {
    const auto s = w.lock();
    return !s || s.get() == subscriber;
  });
}

std::size_t StreamHub::subscriber_count() const {
  std::lock_guard lock(mutex_);
  return static_cast<std::size_t>(
      std::count_if(subscribers_.begin(), subscribers_.end(), [](const auto& w) { return !w.expired(); }));
}

std::int64_t StreamHub::events_published() const {
  std::lock_guard lock(mutex_);
  return event_seq_;
}

void StreamHub::fan_out(StreamKind kind, const SharedText& text, bool urgent) {
  std::vector<std::shared_ptr<StreamSubscriber>> targets;
  {
    std::lock_guard lock(mutex_);
    targets.reserve(subscribers_.size());
    for (const auto& w : subscribers_) {
      if (auto s = w.lock()) targets.push_back(std::move(s));
    }
  }
  for (const auto& s : targets) s->deliver(kind, text, urgent);
}

}  // namespace plumbline::service
