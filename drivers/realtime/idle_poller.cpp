#include "drivers/realtime/idle_poller.hpp"

#include <algorithm>
#include <cstring>
#include <future>
#include <utility>

#include "drivers/realtime/hybrid_wait.hpp"

#if defined(__linux__)
#include <pthread.h>
#include <sched.h>
#endif

namespace plumbline::drivers {

namespace {

#if defined(__linux__)
std::vector<int> allowed_cpus() {
  cpu_set_t set;
  CPU_ZERO(&set);
  std::vector<int> cpus;
  if (::sched_getaffinity(0, sizeof set, &set) != 0) return cpus;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (CPU_ISSET(cpu, &set)) cpus.push_back(cpu);
  }
  return cpus;
}

/// Pins the calling thread to `cpu` in SCHED_IDLE and names it; returns why not.
std::string become_poller(int cpu) {
  if (cpu < 0 || cpu >= CPU_SETSIZE) return "CPU " + std::to_string(cpu) + " does not exist";
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(cpu, &set);
  if (const int error = ::pthread_setaffinity_np(::pthread_self(), sizeof set, &set); error != 0) {
    return "CPU " + std::to_string(cpu) + ": this process may not run on it (" + std::strerror(error) + ")";
  }
  sched_param param{};
  if (const int error = ::pthread_setschedparam(::pthread_self(), SCHED_IDLE, &param); error != 0) {
    return "CPU " + std::to_string(cpu) + ": SCHED_IDLE refused (" + std::strerror(error) + ")";
  }
  const std::string name = "idle-poll/" + std::to_string(cpu);
  ::pthread_setname_np(::pthread_self(), name.c_str());
  return {};
}
#endif

}  // namespace

IdlePoller::IdlePoller(std::vector<int> cpus) : cpus_(std::move(cpus)) {
#if defined(__linux__)
  if (cpus_.empty()) cpus_ = allowed_cpus();
#endif
  std::sort(cpus_.begin(), cpus_.end());
  cpus_.erase(std::unique(cpus_.begin(), cpus_.end()), cpus_.end());
}

IdlePoller::~IdlePoller() { stop(); }

std::string IdlePoller::start() {
  if (running()) return {};
#if defined(__linux__)
  if (cpus_.empty()) return "no CPU to poll on";
  stop_.store(false);
  std::string refused;
  for (const int cpu : cpus_) {
    std::promise<std::string> ready;
    std::future<std::string> reason = ready.get_future();
    threads_.emplace_back([cpu, ready = std::move(ready), this]() mutable {
      const std::string why = become_poller(cpu);
      ready.set_value(why);
      if (!why.empty()) return;
      while (!stop_.load(std::memory_order_relaxed)) cpu_relax();
    });
    refused = reason.get();
    if (!refused.empty()) break;
  }
  if (!refused.empty()) stop();
  return refused;
#else
  return "idle polling is implemented for Linux only";
#endif
}

void IdlePoller::stop() {
  stop_.store(true);
  for (std::thread& t : threads_) t.join();
  threads_.clear();
}

std::string IdlePoller::summary() const {
  std::string list;
  for (const int cpu : cpus_) list += (list.empty() ? "" : ", ") + std::to_string(cpu);
  return "idle polling on CPU" + std::string(cpus_.size() == 1 ? " " : "s ") + list + " (SCHED_IDLE)";
}

}  // namespace plumbline::drivers
