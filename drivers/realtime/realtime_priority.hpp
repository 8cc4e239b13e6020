#pragma once
// Real-time scheduling for the threads that pace robot I/O: the service's 200 Hz control thread and the
// mock robot's wall-clock loop. Both sleep between cycles (they wait for the next IMU sample or the next
// physics step), so the FIFO class costs the rest of the machine only what they compute; without it a
// busy machine delays their wake-ups by milliseconds (measured: the service's loop period jitter p99
// under two compilers went from 4.0 ms to 0.2 ms of cycle time with it).

#include <chrono>
#include <string>
#include <system_error>
#include <vector>

namespace plumbline::drivers {

/// Puts the calling thread in SCHED_FIFO at `priority` (1 to 99). 0 leaves the thread as it is. Returns
/// why the system refused (no CAP_SYS_NICE, a container's limits), or an empty string on success; the
/// caller logs it and runs on at normal priority.
std::string make_this_thread_realtime(int priority);

/// A thread by its id and name (/proc/PID/task/TID/comm).
struct NamedThread {
  int tid = 0;
  std::string name;
};

/// The threads of `process` (0: this one) whose name starts with `prefix`. `error` is set when the list
/// cannot be read (no such process, not Linux).
std::vector<NamedThread> threads_named(const std::string& prefix, std::error_code& error, int process = 0);

/// What make_threads_realtime did.
struct ThreadsMadeRealtime {
  int priority = 0;      ///< the priority asked for (0: nothing was asked)
  int threads = 0;       ///< threads of this process whose name starts with the prefix
  std::string refused;   ///< why not (refused, or none found; empty: every one runs SCHED_FIFO now)
  /// For the caller's log: "2 threads at real-time priority 21 (SCHED_FIFO)" or "at normal priority: why".
  std::string summary() const {
    return refused.empty() ? std::to_string(threads) + " threads at real-time priority " + std::to_string(priority) +
                                 " (SCHED_FIFO)"
                           : "at normal priority: " + refused;
  }
};

/// Puts every thread of this process whose name (/proc/self/task/TID/comm) starts with `name_prefix` in
/// SCHED_FIFO at `priority`: for threads a library starts and names, such as Cyclone DDS's receive
/// threads ("recv", "recvUC", "recvMC"), which its configuration cannot make real-time (Cyclone 0.10
/// knows only "recv" there, and a refused class fails the whole domain instead of running on). 0 leaves
/// them as they are. A library's threads name themselves once they run, so right after the call that
/// started them they may still carry the process's name (measured: the mock robot found none of
/// Cyclone's): with `wait_for_names` the list is read again every 2 ms until it holds threads with the
/// prefix, the same number twice in a row, for at most that long. None found is reported in `refused`.
ThreadsMadeRealtime make_threads_realtime(const std::string& name_prefix, int priority,
                                          std::chrono::milliseconds wait_for_names = std::chrono::milliseconds(0));

}  // namespace plumbline::drivers
