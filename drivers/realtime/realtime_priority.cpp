#include "drivers/realtime/realtime_priority.hpp"

#include <cstring>
#include <filesystem>
#include <fstream>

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

ThreadsMadeRealtime make_threads_realtime(const std::string& name_prefix, int priority) {
  ThreadsMadeRealtime result;
  if (priority <= 0) return result;
  if (priority > 99) {
    result.refused = "real-time priority " + std::to_string(priority) + " is above 99";
    return result;
  }
#if defined(__linux__)
  std::error_code error;
  for (const auto& task : std::filesystem::directory_iterator("/proc/self/task", error)) {
    std::ifstream comm(task.path() / "comm");
    std::string name;
    if (!std::getline(comm, name) || name.rfind(name_prefix, 0) != 0) continue;
    ++result.threads;
    sched_param param{};
    param.sched_priority = priority;
    const auto tid = static_cast<pid_t>(std::stol(task.path().filename().string()));
    if (::sched_setscheduler(tid, SCHED_FIFO, &param) != 0 && result.refused.empty()) {
      result.refused = "SCHED_FIFO refused for thread " + name + ": " + std::strerror(errno);
    }
  }
  if (error) result.refused = "cannot list this process's threads: " + error.message();
#else
  result.refused = "real-time scheduling is implemented for Linux only";
#endif
  return result;
}

}  // namespace plumbline::drivers
