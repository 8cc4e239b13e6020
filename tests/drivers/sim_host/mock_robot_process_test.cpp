// plumbline-mock-robot as a separate process, as the service and the demo use it: its IMU reaches a
// DdsRobotLink on the domain, sensor time runs at --speed times the wall clock, commands reach it, and
// SIGTERM ends it cleanly (exit 0, its writers gone, the link notices).
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>

#include "drivers/dds/dds_robot_link.hpp"
#include "tests/support/child_process.hpp"

namespace plumbline::drivers::sim_host {
namespace {

using plumbline::testing::ChildProcess;
using Clock = std::chrono::steady_clock;

int test_domain() { return 100 + getpid() % 100; }

std::string log_path(const char* name) {
  return (std::filesystem::temp_directory_path() / (std::string(name) + "-" + std::to_string(getpid()) + ".log"))
      .string();
}

TEST(MockRobotProcess, ServesTheImuAtTheRequestedSpeedAndStopsOnSigterm) {
  const double speed = 4.0;
  ChildProcess robot({PLUMBLINE_MOCK_ROBOT_BIN, "--scenario", "missions/scenarios/default.json", "--domain",
                      std::to_string(test_domain()), "--seed", "3", "--speed", std::to_string(speed)},
                     log_path("mock-robot"));

  dds::DdsLinkParams params;
  params.domain_id = static_cast<dds_domainid_t>(test_domain());
  params.link_timeout = std::chrono::milliseconds(500);
  dds::DdsRobotLink link(params);
  SensorBatch batch;

  // First IMU sample (the process has to start and discover the link).
  const auto give_up = Clock::now() + std::chrono::seconds(20);
  std::size_t imu = 0;
  while (imu == 0 && Clock::now() < give_up) {
    link.step();
    link.take_samples(batch);
    imu += batch.imu.size();
  }
  ASSERT_GT(imu, 0u) << robot.log();

  // Two wall seconds of samples: in order, 200 Hz of sensor time, about speed x wall time.
  const TimeNs t0 = link.now();
  const auto w0 = Clock::now();
  TimeNs last = t0;
  std::size_t count = 0, vio = 0, prism = 0, tool = 0, depth = 0, pen = 0, wheels = 0;
  bool ordered = true;
  while (Clock::now() - w0 < std::chrono::seconds(2)) {
    link.step();
    link.take_samples(batch);
    for (const ImuSample& s : batch.imu) {
      ordered = ordered && s.t_ns > last;
      last = s.t_ns;
      ++count;
    }
    vio += batch.vio.size();
    prism += batch.prism.size();
    tool += batch.tool.size();
    depth += batch.depth.size();
    pen += batch.pen.size();
    wheels += batch.wheels.size();
    link.apply(PenCommand{link.now(), false});
  }
  const double wall = std::chrono::duration<double>(Clock::now() - w0).count();
  const double sim = to_seconds(link.now() - t0);
  EXPECT_TRUE(ordered);
  EXPECT_NEAR(sim / wall, speed, 0.25 * speed) << "sensor time " << sim << " s in " << wall << " s";
  EXPECT_GT(static_cast<double>(count), 0.9 * 200.0 * sim) << "IMU samples lost on loopback";
  // Every stream of the robot arrives at its rate in the default scenario (the robot is on the ground:
  // the tool camera sees the board, the depth sensor the ceiling; whether the total station sees the
  // prism there depends on the start yaw, so only that it is not more than its rate).
  EXPECT_GT(static_cast<double>(vio), 0.5 * 30.0 * sim) << "VIO";
  EXPECT_LE(static_cast<double>(prism), 1.5 * 15.0 * sim) << "prism";
  EXPECT_GT(static_cast<double>(tool), 0.5 * 60.0 * sim) << "tool pose";
  EXPECT_GT(static_cast<double>(depth), 0.5 * 30.0 * sim) << "depth";
  EXPECT_GT(static_cast<double>(pen), 0.5 * 20.0 * sim) << "pen state";
  EXPECT_GT(static_cast<double>(wheels), 0.5 * 50.0 * sim) << "wheel state";
  EXPECT_TRUE(link.robot_alive());

  robot.signal(SIGTERM);
  const auto rc = robot.wait(std::chrono::seconds(5));
  ASSERT_TRUE(rc.has_value()) << "did not stop on SIGTERM";
  EXPECT_EQ(*rc, 0) << robot.log();
  EXPECT_NE(robot.log().find("commands received"), std::string::npos) << robot.log();
  const auto gone = Clock::now() + std::chrono::seconds(3);
  while (link.robot_alive() && Clock::now() < gone) link.step();
  EXPECT_FALSE(link.robot_alive());
}

TEST(MockRobotProcess, RefusesAMissingScenario) {
  ChildProcess robot({PLUMBLINE_MOCK_ROBOT_BIN, "--scenario", "missions/scenarios/no-such.json", "--domain", "7"},
                     log_path("mock-robot-bad"));
  const auto rc = robot.wait(std::chrono::seconds(5));
  ASSERT_TRUE(rc.has_value());
  EXPECT_NE(*rc, 0);
  EXPECT_NE(robot.log().find("no-such.json"), std::string::npos) << robot.log();
}

}  // namespace
}  // namespace plumbline::drivers::sim_host
