#include "drivers/realtime/realtime_priority.hpp"

#include <cstring>

#if defined(__linux__)
#include <pthread.h>
#include <sched.h>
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

}  // namespace plumbline::drivers
