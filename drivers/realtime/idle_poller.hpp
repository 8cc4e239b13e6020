#pragma once
// IdlePoller: keeps CPUs out of their idle halt while the control loop runs, so that a wake-up (a
// timer's, a datagram's) finds its CPU awake. An idle Linux CPU halts; in a virtual machine the halt
// hands the vCPU back to the hypervisor, and waking it again is the host's scheduling decision: on the
// development VM (Firecracker, no cpuidle driver, so PM QoS through /dev/cpu_dma_latency changes
// nothing) a SCHED_FIFO thread's periodic wake-up was late by p99 0.18 to 0.57 ms and p99.9 2.0 to
// 2.8 ms with the CPUs idle, and by p99 0.06 to 0.07 ms with a poller on each CPU (docs/api.md,
// "Control-loop timing"). That tail, in the mock robot's IMU publication and in the wake-ups of the
// service's threads, was most of the control loop's period jitter.
//
// One thread per CPU, pinned to it, in SCHED_IDLE (below every normal thread: it runs only when the CPU
// would otherwise halt, and a waking thread preempts it at once), spinning with the pause instruction.
// The price is the CPUs' idle time, burnt rather than halted: power on a battery, and on a shared host
// the other guests' share. The kernel's own `idle=poll` does the same for the whole machine; this one
// runs only while the service has a robot to control.

#include <atomic>
#include <string>
#include <thread>
#include <vector>

namespace plumbline::drivers {

class IdlePoller {
 public:
  /// `cpus`: the CPUs to keep awake; empty: every CPU this process may run on (its affinity mask).
  explicit IdlePoller(std::vector<int> cpus = {});
  ~IdlePoller();
  IdlePoller(const IdlePoller&) = delete;
  IdlePoller& operator=(const IdlePoller&) = delete;

  /// Starts the pollers (nothing if they run). Returns why not, naming the CPU (one the process may not
  /// run on, or a scheduling class refused), with none left running; empty on success.
  std::string start();
  /// Stops and joins the pollers (nothing if none run).
  void stop();
  bool running() const { return !threads_.empty(); }
  /// The CPUs kept awake (or to be), ascending.
  const std::vector<int>& cpus() const { return cpus_; }
  /// For the log: "idle polling on CPUs 0, 1 (SCHED_IDLE)".
  std::string summary() const;

 private:
  std::vector<int> cpus_;
  std::atomic<bool> stop_{false};
  std::vector<std::thread> threads_;
};

}  // namespace plumbline::drivers
