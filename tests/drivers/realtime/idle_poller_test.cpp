// The idle pollers: one thread per CPU asked for, pinned to it, in SCHED_IDLE, named idle-poll/N, gone
// after stop(); every CPU the process may run on when none is named; a CPU it may not run on is refused
// by name with none left running.
#include "drivers/realtime/idle_poller.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/types.h>

#include <fstream>
#include <map>
#include <string>
#include <system_error>

#include <gtest/gtest.h>

#include "drivers/realtime/realtime_priority.hpp"

namespace plumbline::drivers {
namespace {

struct PollerThread {
  int policy = -1;
  std::string affinity;  ///< /proc's Cpus_allowed_list
};

/// This process's threads named idle-poll/N, by N.
std::map<int, PollerThread> poller_threads() {
  std::map<int, PollerThread> found;
  std::error_code error;
  for (const NamedThread& t : threads_named("idle-poll/", error)) {
    PollerThread p;
    p.policy = ::sched_getscheduler(t.tid);
    std::ifstream status("/proc/self/task/" + std::to_string(t.tid) + "/status");
    for (std::string line; std::getline(status, line);) {
      if (line.rfind("Cpus_allowed_list:", 0) == 0)
        p.affinity = line.substr(line.find_first_not_of(" \t", 18));
    }
    found[std::stoi(t.name.substr(10))] = p;
  }
  EXPECT_FALSE(error) << error.message();
  return found;
}

int first_allowed_cpu() {
  cpu_set_t set;
  CPU_ZERO(&set);
  EXPECT_EQ(::sched_getaffinity(0, sizeof set, &set), 0);
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu) {
    if (CPU_ISSET(cpu, &set)) return cpu;
  }
  return -1;
}

TEST(IdlePoller, OneSchedIdleThreadPinnedToEachCpuAskedFor) {
  const int cpu = first_allowed_cpu();
  ASSERT_GE(cpu, 0);
  IdlePoller poller({cpu});
  EXPECT_TRUE(poller.cpus() == std::vector<int>{cpu});
  EXPECT_TRUE(poller_threads().empty());
  ASSERT_EQ(poller.start(), "");
  EXPECT_TRUE(poller.running());
  const std::map<int, PollerThread> threads = poller_threads();
  ASSERT_EQ(threads.size(), 1u);
  ASSERT_EQ(threads.count(cpu), 1u);
  EXPECT_EQ(threads.at(cpu).policy, SCHED_IDLE);
  EXPECT_EQ(threads.at(cpu).affinity, std::to_string(cpu));
  EXPECT_EQ(poller.summary(), "idle polling on CPU " + std::to_string(cpu) + " (SCHED_IDLE)");
  EXPECT_EQ(poller.start(), "");  // running: nothing more started
  EXPECT_EQ(poller_threads().size(), 1u);
  poller.stop();
  EXPECT_FALSE(poller.running());
  EXPECT_TRUE(poller_threads().empty());
  ASSERT_EQ(poller.start(), "");  // and again after a stop
  EXPECT_EQ(poller_threads().size(), 1u);
}

TEST(IdlePoller, NoCpuNamedPollsOnEveryCpuTheProcessMayRunOn) {
  cpu_set_t set;
  CPU_ZERO(&set);
  ASSERT_EQ(::sched_getaffinity(0, sizeof set, &set), 0);
  IdlePoller poller;
  EXPECT_EQ(static_cast<int>(poller.cpus().size()), CPU_COUNT(&set));
  for (const int cpu : poller.cpus()) EXPECT_TRUE(CPU_ISSET(cpu, &set)) << cpu;
  {
    IdlePoller scoped;
    ASSERT_EQ(scoped.start(), "");
    EXPECT_EQ(poller_threads().size(), scoped.cpus().size());
  }
  EXPECT_TRUE(poller_threads().empty());  // the destructor stops them
}

TEST(IdlePoller, ACpuTheProcessMayNotRunOnIsRefusedByName) {
  const int cpu = first_allowed_cpu();
  IdlePoller poller({cpu, CPU_SETSIZE - 1});
  const std::string refused = poller.start();
  EXPECT_NE(refused.find("CPU " + std::to_string(CPU_SETSIZE - 1)), std::string::npos) << refused;
  EXPECT_FALSE(poller.running());
  EXPECT_TRUE(poller_threads().empty());
  IdlePoller negative({-1});
  EXPECT_NE(negative.start().find("CPU -1 does not exist"), std::string::npos);
}

}  // namespace
}  // namespace plumbline::drivers
