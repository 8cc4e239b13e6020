// The mock robot's cost: one 1 ms lock-step cycle (apply the commands, step, take the samples) with the
// analytic tool camera must stay below 5 us (200x real time); one rendered tool-camera frame.
#include <benchmark/benchmark.h>

#include "drivers/sim/charuco_renderer.hpp"
#include "drivers/sim/mock_robot.hpp"

namespace {

using namespace plumbline;
using namespace plumbline::drivers::sim;

// The full system pressed against the ceiling with the wheels driving: every model is active.
void BM_SimStep(benchmark::State& state) {
  Scenario s;
  MockRobot robot(s);
  BodyState start;
  start.p_BI = Eigen::Vector3d(4.0, 3.0, s.ceiling.height - 0.18 + 0.01);
  robot.set_base_state(start);
  BaseReference ref;
  ref.X_OI = robot.X_BO().inverse() * geometry::RigidTransform(start.p_BI);
  ref.a_OI_O = Eigen::Vector3d(0.0, 0.0, 15.0 / 4.637);
  WheelSpeedCommand wheels;
  wheels.omega = {0.5, -0.25, -0.25};
  PenCommand pen;
  drivers::SensorBatch batch;
  for (int i = 0; i < 2000; ++i) {
    robot.apply(ref);
    robot.step();
  }
  for (auto _ : state) {
    ref.t_ns = wheels.t_ns = pen.t_ns = robot.now();
    robot.apply(ref);
    robot.apply(wheels);
    robot.apply(pen);
    robot.step();
    robot.take_samples(batch);
    benchmark::DoNotOptimize(batch.imu.data());
  }
  state.counters["real_time_factor"] =
      benchmark::Counter(static_cast<double>(state.iterations()) * 1e-3, benchmark::Counter::kIsRate);
}
BENCHMARK(BM_SimStep);

void BM_ToolCameraRenderedFrame(benchmark::State& state) {
  ToolCameraParams p;
  CharucoRenderer renderer(p, Random(1, RandomStream::kRenderer));
  const geometry::RigidTransform X_ST(Eigen::Vector3d(0.002, -0.003, 0.105));
  for (auto _ : state) benchmark::DoNotOptimize(renderer.sample(0, X_ST));
}
BENCHMARK(BM_ToolCameraRenderedFrame)->Unit(benchmark::kMillisecond);

}  // namespace
