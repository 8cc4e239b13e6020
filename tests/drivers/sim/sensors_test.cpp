// Sensor statistics of the mock robot against their configured noise: mean, standard deviation, an
// Allan-variance check of the IMU's white noise and bias random walk, the total station's range-
// dependent noise, lock loss and outliers, the tool camera's mean errors, timing, latency, dropouts.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "core/geometry/so3.hpp"
#include "drivers/sim/mock_robot.hpp"
#include "drivers/sim/sensor_models.hpp"
#include "tests/drivers/sim/sim_test_support.hpp"

namespace plumbline::drivers::sim {
namespace {

struct Stats {
  double mean = 0.0, sd = 0.0;
};

Stats stats(const std::vector<double>& x) {
  Stats s;
  for (double v : x) s.mean += v;
  s.mean /= x.size();
  for (double v : x) s.sd += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(s.sd / (x.size() - 1));
  return s;
}

// Overlapping-free Allan variance of a rate series y (sample period dt) at cluster time m dt.
double allan_variance(const std::vector<double>& y, int m) {
  std::vector<double> means;
  for (std::size_t i = 0; i + m <= y.size(); i += m) {
    double sum = 0.0;
    for (int k = 0; k < m; ++k) sum += y[i + k];
    means.push_back(sum / m);
  }
  double acc = 0.0;
  for (std::size_t i = 1; i < means.size(); ++i) acc += (means[i] - means[i - 1]) * (means[i] - means[i - 1]);
  return acc / (2.0 * (means.size() - 1));
}

TEST(MockRobotSensors, ImuWhiteNoiseMatchesTheDatasheetDensities) {
  ImuParams p;
  p.gyro_bias_random_walk = 0.0;
  p.accel_bias_random_walk = 0.0;
  ImuModel imu(p, Random(3, RandomStream::kImu));
  const double dt = 1.0 / 200.0;
  std::vector<double> gx, az;
  for (int i = 0; i < 40000; ++i) {
    const ImuSample s = imu.sample(i, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), dt);
    gx.push_back(s.gyro_I.x());
    az.push_back(s.accel_I.z());
  }
  const Stats g = stats(gx), a = stats(az);
  EXPECT_NEAR(g.sd, p.gyro_noise_density / std::sqrt(dt), 0.02 * p.gyro_noise_density / std::sqrt(dt));
  EXPECT_NEAR(a.sd, p.accel_noise_density / std::sqrt(dt), 0.02 * p.accel_noise_density / std::sqrt(dt));
  // The mean is gravity plus the turn-on bias.
  EXPECT_NEAR(g.mean, imu.gyro_bias().x(), 4.0 * g.sd / std::sqrt(gx.size()));
  EXPECT_NEAR(a.mean, 9.81 + imu.accel_bias().z(), 4.0 * a.sd / std::sqrt(az.size()));
  // Allan deviation of white noise falls as N / sqrt(tau).
  for (int m : {10, 100}) {
    const double tau = m * dt;
    EXPECT_NEAR(std::sqrt(allan_variance(gx, m)), p.gyro_noise_density / std::sqrt(tau),
                0.15 * p.gyro_noise_density / std::sqrt(tau));
  }
}

TEST(MockRobotSensors, ImuBiasRandomWalkHasTheConfiguredAllanSlope) {
  ImuParams p;
  p.gyro_noise_density = 0.0;
  p.accel_noise_density = 0.0;
  p.gyro_turn_on_bias = 0.0;
  const double dt = 1.0 / 200.0;
  // Allan variance of a rate random walk K: K^2 tau / 3. Averaged over independent seeds.
  const int m = 2000;  // tau = 10 s
  double avar = 0.0;
  const int runs = 8;
  for (int seed = 0; seed < runs; ++seed) {
    ImuModel imu(p, Random(100 + seed, RandomStream::kImu));
    std::vector<double> gz;
    for (int i = 0; i < 200000; ++i) {
      gz.push_back(imu.sample(i, Eigen::Matrix3d::Identity(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), dt)
                       .gyro_I.z());
    }
    avar += allan_variance(gz, m) / runs;
  }
  const double expected = p.gyro_bias_random_walk * p.gyro_bias_random_walk * (m * dt) / 3.0;
  EXPECT_NEAR(avar, expected, 0.25 * expected);
}

TEST(MockRobotSensors, PrismNoiseGrowsWithRangeAndOutliersAreRare) {
  PrismParams p;
  p.outlier_probability = 0.0;
  for (double range : {2.0, 20.0}) {
    PrismModel prism(p, Eigen::Vector3d::Zero(), Random(5, RandomStream::kPrism));
    const Eigen::Vector3d truth(range, 0.0, 0.0);
    std::vector<double> y;
    for (int i = 0; i < 20000; ++i) y.push_back(prism.sample(i, truth)->p_BP.y());
    const Stats s = stats(y);
    const double sigma = p.sigma + p.beam_divergence * range;
    EXPECT_NEAR(s.sd, sigma, 0.03 * sigma) << range;
    EXPECT_NEAR(s.mean, 0.0, 4.0 * sigma / std::sqrt(y.size()));
  }
  p.outlier_probability = 0.01;
  p.sigma = 0.0;  // isolate the outliers
  p.beam_divergence = 0.0;
  PrismModel prism(p, Eigen::Vector3d::Zero(), Random(6, RandomStream::kPrism));
  int far = 0;
  for (int i = 0; i < 20000; ++i) far += (prism.sample(i, Eigen::Vector3d(5, 0, 0))->p_BP.x() - 5.0) > 0.0045;
  EXPECT_EQ(far, prism.outliers());
  EXPECT_NEAR(prism.outliers(), 200, 50);
}

TEST(MockRobotSensors, PrismLockIsLostBehindTheBaseAndRegained) {
  PrismParams p;
  PrismModel prism(p, Eigen::Vector3d::Zero(), Random(7, RandomStream::kPrism));
  const Eigen::Vector3d base(3.0, 0.0, 0.0);
  prism.update_lock(0, base + Eigen::Vector3d(0.15, 0.0, 0.0), base);  // prism behind the hub
  EXPECT_FALSE(prism.locked());
  EXPECT_FALSE(prism.sample(0, base).has_value());
  const Eigen::Vector3d visible = base + Eigen::Vector3d(-0.15, 0.0, 0.0);  // station side
  prism.update_lock(from_seconds(0.1), visible, base);
  prism.update_lock(from_seconds(0.5), visible, base);
  EXPECT_FALSE(prism.locked());
  prism.update_lock(from_seconds(1.2), visible, base);
  EXPECT_TRUE(prism.locked());
}

TEST(MockRobotSensors, AnalyticToolCameraHasThePapersMeanErrors) {
  ToolCameraParams p;
  ToolCameraAnalytic tool(p, Random(8, RandomStream::kTool));
  const geometry::RigidTransform X_ST(Eigen::Vector3d(0.003, -0.002, 0.105));
  double position = 0.0, yaw = 0.0;
  const int n = 20000;
  for (int i = 0; i < n; ++i) {
    const geometry::RigidTransform m = tool.sample(i, X_ST).X_ST;
    position += (m.translation() - X_ST.translation()).norm() / n;
    yaw += std::abs(geometry::log_so3(X_ST.rotation().transpose() * m.rotation()).z()) / n;
  }
  EXPECT_NEAR(position, 0.8e-3, 0.03e-3);                 // paper: 0.8 mm
  EXPECT_NEAR(yaw * 180.0 / M_PI, 0.2, 0.01);             // paper: 0.2 deg
}

TEST(MockRobotSensors, DepthReadsTheCeilingDistanceWithItsNoise) {
  Scenario s;
  const CeilingSurface ceiling(s.ceiling);
  DepthModel depth(s.sensors.depth, Random(9, RandomStream::kDepth));
  const geometry::RigidTransform X_BI(Eigen::Vector3d(3.0, 3.0, 1.0));
  std::vector<double> d;
  for (int i = 0; i < 20000; ++i) d.push_back(depth.sample(i, X_BI, ceiling)->distance);
  const Stats st = stats(d);
  const double sigma = s.sensors.depth.sigma + s.sensors.depth.sigma_per_range * 2.0;
  EXPECT_NEAR(st.mean, 2.0, 4.0 * sigma / std::sqrt(d.size()));
  EXPECT_NEAR(st.sd, sigma, 0.03 * sigma);
  EXPECT_FALSE(depth.sample(0, geometry::RigidTransform(Eigen::Vector3d(3.0, 3.0, 2.95)), ceiling).has_value());
}

TEST(MockRobotSensors, StreamsHaveTheirRatesLatencyAndDropouts) {
  Scenario s = testing::quiet_scenario(1.5);
  s.sensors.vio.timing.dropouts.push_back({2.0, 3.0});
  MockRobot robot(s);
  robot.apply(testing::reference_in_building(robot, robot.X_BI().translation()));
  SensorBatch batch;
  std::vector<TimeNs> prism_t, vio_t;
  TimeNs worst_prism_lag = 0;
  int imu = 0, tool = 0, depth = 0;
  for (int i = 0; i < 5000; ++i) {
    robot.step();
    robot.take_samples(batch);
    imu += batch.imu.size();
    tool += batch.tool.size();
    depth += batch.depth.size();
    for (const auto& p : batch.prism) {
      prism_t.push_back(p.t_ns);
      worst_prism_lag = std::max(worst_prism_lag, robot.now() - p.t_ns);
      EXPECT_GE(robot.now() - p.t_ns, from_seconds(s.sensors.prism.timing.latency));
    }
    for (const auto& v : batch.vio) vio_t.push_back(v.t_ns);
  }
  EXPECT_NEAR(imu, 1000, 2);
  EXPECT_NEAR(tool, 300, 2);
  EXPECT_NEAR(depth, 150, 2);
  EXPECT_NEAR(static_cast<double>(prism_t.size()), 75.0, 6.0);
  EXPECT_LE(worst_prism_lag, from_seconds(s.sensors.prism.timing.latency) + robot.period());
  // Irregular total-station intervals around 1/15 s.
  std::vector<double> intervals;
  for (std::size_t i = 1; i < prism_t.size(); ++i) intervals.push_back(to_seconds(prism_t[i] - prism_t[i - 1]));
  const Stats iv = stats(intervals);
  EXPECT_NEAR(iv.mean, 1.0 / 15.0, 0.004);
  EXPECT_GT(iv.sd, 0.005);
  // No VIO sample acquired inside the scripted window; 30 Hz elsewhere.
  for (TimeNs t : vio_t) EXPECT_FALSE(t >= from_seconds(2.0) && t < from_seconds(3.0));
  EXPECT_NEAR(static_cast<double>(vio_t.size()), 120.0, 3.0);
}

TEST(MockRobotSensors, VioFrameDriftsWithDistanceUnlessStateIsPerfect) {
  for (bool perfect : {false, true}) {
    Scenario s = testing::quiet_scenario(1.5);
    s.ablation.perfect_state = perfect;
    MockRobot robot(s);
    const geometry::RigidTransform X_BO0 = robot.X_BO();
    // Fly 2 m and back, with the reference in the (drifting) O frame as the software would give it.
    const Eigen::Vector3d start = robot.X_BI().translation();
    const Eigen::Vector3d away = start + Eigen::Vector3d(2.0, 0.0, 0.0);
    for (const Eigen::Vector3d& goal : {away, start}) {
      BaseReference ref = testing::reference_in_building(robot, goal);
      robot.apply(ref);
      testing::run(robot, 6.0);
    }
    const double drift = (robot.X_BO().translation() - X_BO0.translation()).norm();
    if (perfect) {
      EXPECT_EQ(drift, 0.0);
    } else {
      EXPECT_GT(drift, 1e-3);   // about 1% of 4 m per axis
      EXPECT_LT(drift, 0.15);
    }
    // The controller tracks in O: the body's pose in O is where the reference put it.
    EXPECT_LT((robot.X_OI().translation() - (X_BO0.inverse() * start)).norm(), 0.2);
  }
}

TEST(MockRobotSensors, TrueExtrinsicsDifferFromCadByTheTolerances) {
  Scenario s;
  MockRobot robot(s);
  const double prism = (robot.true_extrinsics().p_IP - robot.cad_extrinsics().p_IP).norm();
  EXPECT_GT(prism, 1e-4);
  EXPECT_LT(prism, 0.02);
  s.seed = 2;
  MockRobot other(s);
  EXPECT_NE(other.true_extrinsics().p_IP, robot.true_extrinsics().p_IP);
}

}  // namespace
}  // namespace plumbline::drivers::sim
