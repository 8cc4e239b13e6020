// The service side (DdsRobotLink) and the robot side (DdsRobotHost) over real Cyclone DDS on loopback,
// with a scripted robot behind the host: commands reach the robot, samples reach the service in order,
// and each side notices when the other goes away.
#include "drivers/dds/dds_robot_link.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <thread>
#include <unistd.h>

#include "drivers/dds/dds_robot_host.hpp"

namespace plumbline::drivers::dds {
namespace {

dds_domainid_t test_domain() { return static_cast<dds_domainid_t>(1 + getpid() % 99); }

// A robot that produces one IMU sample and one depth sample per 5 ms step and records its commands.
class ScriptedRobot final : public RobotInterface {
 public:
  void apply(const BaseReference& r) override {
    std::lock_guard lock(mutex);
    last_reference = r;
  }
  void apply(const WheelSpeedCommand& c) override {
    std::lock_guard lock(mutex);
    last_wheels = c;
  }
  void apply(const PenCommand& c) override {
    std::lock_guard lock(mutex);
    pen = c.extend;
  }
  void step() override {
    t_ += period();
    pending_.imu.push_back({t_, {0.0, 0.0, 9.81}, {0.0, 0.0, 0.0}});
    pending_.depth.push_back({t_, 0.8});
    pending_.pen.push_back({t_, pen});
  }
  TimeNs now() const override { return t_; }
  TimeNs period() const override { return 5 * kNsPerMillisecond; }
  void take_samples(SensorBatch& batch) override {
    batch.clear();
    std::swap(batch, pending_);
  }

  std::mutex mutex;
  BaseReference last_reference;
  WheelSpeedCommand last_wheels;
  bool pen = false;

 private:
  TimeNs t_ = 0;
  SensorBatch pending_;
};

TEST(DdsRobotLink, CommandsAndSamplesCrossAndLivenessIsSupervised) {
  ScriptedRobot robot;
  DdsLinkParams link_params;
  link_params.domain_id = test_domain();
  link_params.link_timeout = std::chrono::milliseconds(400);
  DdsRobotLink link(link_params);

  std::atomic<bool> run{true};
  std::atomic<bool> service_seen{false};
  std::thread host_thread([&] {
    DdsHostParams host_params;
    host_params.domain_id = test_domain();
    DdsRobotHost host(host_params, robot);
    while (run) {
      host.pump();
      robot.step();
      if (host.service_alive()) service_seen = true;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });

  // Sensor time advances with the robot's IMU; samples arrive in order.
  SensorBatch batch;
  std::vector<TimeNs> stamps;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (stamps.size() < 100 && std::chrono::steady_clock::now() < deadline) {
    link.step();
    link.take_samples(batch);
    for (const ImuSample& s : batch.imu) stamps.push_back(s.t_ns);
    BaseReference ref;
    ref.t_ns = link.now();
    ref.v_OI_O = Eigen::Vector3d(0.1, 0.0, 0.0);
    link.apply(ref);
    link.apply(PenCommand{link.now(), true});
  }
  ASSERT_GE(stamps.size(), 100u);
  for (std::size_t i = 1; i < stamps.size(); ++i) EXPECT_GT(stamps[i], stamps[i - 1]);
  EXPECT_EQ(link.now(), stamps.back());
  EXPECT_TRUE(link.robot_alive());
  {
    std::lock_guard lock(robot.mutex);
    EXPECT_EQ(robot.last_reference.v_OI_O.x(), 0.1);
    EXPECT_TRUE(robot.pen);
  }
  EXPECT_TRUE(service_seen);

  run = false;
  host_thread.join();
  // The robot process is gone: within the link timeout the service knows.
  const auto gone = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  while (link.robot_alive() && std::chrono::steady_clock::now() < gone) link.step();
  EXPECT_FALSE(link.robot_alive());
}

}  // namespace
}  // namespace plumbline::drivers::dds
