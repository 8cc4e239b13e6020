// Threads made real-time by name: a named thread of this process is found; priority 0 changes
// nothing; a priority above 99 is refused with the reason.
#include "drivers/realtime/realtime_priority.hpp"

#include <pthread.h>
#include <sched.h>
#include <unistd.h>

#include <atomic>
#include <system_error>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace plumbline::drivers {
namespace {

TEST(ThreadsMadeRealtime, FindsTheNamedThreadsOfThisProcess) {
  std::atomic<bool> named{false}, stop{false};
  std::thread worker([&] {
    pthread_setname_np(pthread_self(), "plrt-test-w");
    named = true;
    while (!stop) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  });
  while (!named) std::this_thread::yield();
  const ThreadsMadeRealtime r = make_threads_realtime("plrt-test", 5);
  EXPECT_EQ(r.threads, 1);
  EXPECT_EQ(r.priority, 5);
  if (r.refused.empty()) {  // with the privilege: the thread runs SCHED_FIFO at 5 now
    EXPECT_EQ(r.summary(), "1 threads at real-time priority 5 (SCHED_FIFO)");
    int policy = 0;
    sched_param param{};
    ASSERT_EQ(pthread_getschedparam(worker.native_handle(), &policy, &param), 0);
    EXPECT_EQ(policy, SCHED_FIFO);
    EXPECT_EQ(param.sched_priority, 5);
  } else {
    EXPECT_NE(r.refused.find("plrt-test-w"), std::string::npos) << r.refused;
  }
  stop = true;
  worker.join();
}

TEST(ThreadsNamed, ListsThisProcessOrAnotherAndSaysWhenItCannot) {
  std::atomic<bool> named{false}, stop{false};
  std::thread worker([&] {
    pthread_setname_np(pthread_self(), "plrt-list-w");
    named = true;
    while (!stop) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  });
  while (!named) std::this_thread::yield();
  std::error_code error;
  const std::vector<NamedThread> mine = threads_named("plrt-list", error);
  EXPECT_FALSE(error);
  ASSERT_EQ(mine.size(), 1u);
  EXPECT_EQ(mine[0].name, "plrt-list-w");
  EXPECT_EQ(threads_named("plrt-list", error, static_cast<int>(::getpid())).size(), 1u);  // by its id
  EXPECT_FALSE(error);
  EXPECT_TRUE(threads_named("plrt-list", error, 0x3fffffff).empty());  // no such process
  EXPECT_TRUE(error);
  stop = true;
  worker.join();
}

// A library's thread names itself once it runs: waited for, it is found; not waited for, the reason says
// none was.
TEST(ThreadsMadeRealtime, AThreadThatNamesItselfLateIsFoundWhenWaitedFor) {
  for (const int wait_ms : {0, 500}) {
    std::atomic<bool> named{false}, stop{false};
    std::thread worker([&] {
      std::this_thread::sleep_for(std::chrono::milliseconds(30));
      pthread_setname_np(pthread_self(), "plrt-late-w");
      named = true;
      while (!stop) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    });
    const ThreadsMadeRealtime r = make_threads_realtime("plrt-late", 5, std::chrono::milliseconds(wait_ms));
    if (wait_ms == 0) {
      EXPECT_EQ(r.threads, 0);
      EXPECT_NE(r.refused.find("no thread"), std::string::npos) << r.refused;
    } else {
      EXPECT_TRUE(named);
      EXPECT_EQ(r.threads, 1);
    }
    stop = true;
    worker.join();
  }
}

TEST(ThreadsMadeRealtime, PriorityZeroChangesNothing) {
  const ThreadsMadeRealtime r = make_threads_realtime("", 0);
  EXPECT_EQ(r.threads, 0);
  EXPECT_TRUE(r.refused.empty());
}

TEST(ThreadsMadeRealtime, APriorityAbove99IsRefused) {
  const ThreadsMadeRealtime r = make_threads_realtime("", 100);
  EXPECT_EQ(r.threads, 0);
  EXPECT_NE(r.refused.find("above 99"), std::string::npos);
}

}  // namespace
}  // namespace plumbline::drivers
