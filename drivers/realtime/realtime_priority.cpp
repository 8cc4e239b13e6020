#include "drivers/realtime/realtime_priority.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <thread>
#include <utility>
#include <vector>

#if defined(__linux__)
#include <pthread.h>
#include <sched.h>
#include <sys/types.h>
#endif

namespace plumbline::drivers {

std::string make_this_thread_realtime(int priority) {
  if (priority <= 0) return {};
  if (priority > 99) return "real-time priority " + std::to_string(priority) + " is above 99";
#if defined(__linux__)
  sched_param param{};
  param.sched_priority = priority;
  const int error = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &param);
  if (error != 0) return std::string("SCHED_FIFO refused: ") + std::strerror(error);
  return {};
#else
  return "real-time scheduling is implemented for Linux only";
#endif
}

std::vector<NamedThread> threads_named(const std::string& prefix, std::error_code& error, int process) {
  std::vector<NamedThread> found;
#if defined(__linux__)
  const std::string tasks = process > 0 ? "/proc/" + std::to_string(process) + "/task" : "/proc/self/task";
  for (const auto& task : std::filesystem::directory_iterator(tasks, error)) {
    std::ifstream comm(task.path() / "comm");
    std::string name;
    if (!std::getline(comm, name) || name.rfind(prefix, 0) != 0) continue;
    found.push_back({std::stoi(task.path().filename().string()), name});
  }
#else
  error = std::make_error_code(std::errc::function_not_supported);
#endif
  return found;
}

ThreadsMadeRealtime make_threads_realtime(const std::string& name_prefix, int priority,
                                          std::chrono::milliseconds wait_for_names) {
  ThreadsMadeRealtime result;
  if (priority <= 0) return result;
  result.priority = priority;
  if (priority > 99) {
    result.refused = "real-time priority " + std::to_string(priority) + " is above 99";
    return result;
  }
#if defined(__linux__)
  std::error_code error;
  auto found = threads_named(name_prefix, error);
  const auto give_up = std::chrono::steady_clock::now() + wait_for_names;
  std::size_t previous = 0;
  while (!error && (found.empty() || found.size() != previous) && std::chrono::steady_clock::now() < give_up) {
    previous = found.size();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
    found = threads_named(name_prefix, error);
  }
  if (error) {
    result.refused = "cannot list this process's threads: " + error.message();
    return result;
  }
  for (const auto& [tid, name] : found) {
    ++result.threads;
    sched_param param{};
    param.sched_priority = priority;
    if (::sched_setscheduler(tid, SCHED_FIFO, &param) != 0 && result.refused.empty()) {
      result.refused = "SCHED_FIFO refused for thread " + name + ": " + std::strerror(errno);
    }
  }
  if (found.empty()) result.refused = "no thread of this process is named " + name_prefix + "*";
#else
  (void)wait_for_names;
  result.refused = "real-time scheduling is implemented for Linux only";
#endif
  return result;
}

}  // namespace plumbline::drivers
