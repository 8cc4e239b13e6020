// The same seed gives bit-identical outputs; another seed does not.
#include <gtest/gtest.h>

#include <cstring>
#include <vector>

#include "drivers/sim/mock_robot.hpp"
#include "tests/drivers/sim/sim_test_support.hpp"

namespace plumbline::drivers::sim {
namespace {

// Every number the robot put out in 3 s of disturbed flight with a wheel and pen command, as raw bytes.
std::vector<double> record(std::uint64_t seed) {
  Scenario s;
  s.seed = seed;
  s.start.height = 1.5;
  s.sensors.vio.jump_rate = 0.5;
  s.sensors.prism.timing.random_dropout_rate = 0.5;
  s.sensors.prism.timing.random_dropout_mean = 0.2;
  MockRobot robot(s);
  robot.apply(testing::reference_in_building(robot, robot.X_BI().translation() + Eigen::Vector3d(0.3, 0.1, 0.2)));
  WheelSpeedCommand wheels;
  wheels.omega = {1.0, -0.5, 0.2};
  robot.apply(wheels);
  std::vector<double> out;
  SensorBatch b;
  auto push_pose = [&](const geometry::RigidTransform& X) {
    out.insert(out.end(), X.rotation().data(), X.rotation().data() + 9);
    out.insert(out.end(), X.translation().data(), X.translation().data() + 3);
  };
  for (int i = 0; i < 3000; ++i) {
    robot.step();
    robot.take_samples(b);
    for (const auto& s : b.imu) {
      out.push_back(static_cast<double>(s.t_ns));
      out.insert(out.end(), s.accel_I.data(), s.accel_I.data() + 3);
      out.insert(out.end(), s.gyro_I.data(), s.gyro_I.data() + 3);
    }
    for (const auto& s : b.vio) push_pose(s.X_OV);
    for (const auto& s : b.prism) {
      out.push_back(static_cast<double>(s.t_ns));
      out.insert(out.end(), s.p_BP.data(), s.p_BP.data() + 3);
    }
    for (const auto& s : b.tool) push_pose(s.X_ST);
    for (const auto& s : b.depth) out.push_back(s.distance);
    for (const auto& s : b.wheels) out.insert(out.end(), s.omega.begin(), s.omega.end());
  }
  push_pose(robot.X_BI());
  push_pose(robot.X_BT());
  push_pose(robot.X_BO());
  return out;
}

TEST(MockRobotDeterminism, SameSeedGivesBitIdenticalOutputs) {
  const std::vector<double> a = record(42), b = record(42);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 5000u);
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
}

TEST(MockRobotDeterminism, AnotherSeedGivesOtherOutputs) {
  const std::vector<double> a = record(42), c = record(43);
  const std::size_t n = std::min(a.size(), c.size());
  EXPECT_TRUE(a.size() != c.size() || std::memcmp(a.data(), c.data(), n * sizeof(double)) != 0);
}

}  // namespace
}  // namespace plumbline::drivers::sim
