// Geometry primitives on the hot paths of the estimator and the 200 Hz control loop.
#include <benchmark/benchmark.h>

#include "core/geometry/frame_chain.hpp"
#include "core/geometry/se3.hpp"
#include "core/geometry/so3.hpp"

namespace {

using namespace plumbline::geometry;

void BM_ExpSO3(benchmark::State& state) {
  Eigen::Vector3d phi(0.1, -0.2, 0.3);
  for (auto _ : state) {
    benchmark::DoNotOptimize(phi);
    benchmark::DoNotOptimize(exp_so3(phi));
  }
}
BENCHMARK(BM_ExpSO3);

void BM_LogSO3(benchmark::State& state) {
  const Eigen::Matrix3d R = exp_so3(Eigen::Vector3d(0.1, -0.2, 0.3));
  for (auto _ : state) {
    benchmark::DoNotOptimize(R);
    benchmark::DoNotOptimize(log_so3(R));
  }
}
BENCHMARK(BM_LogSO3);

void BM_RightJacobianSO3(benchmark::State& state) {
  Eigen::Vector3d phi(0.1, -0.2, 0.3);
  for (auto _ : state) {
    benchmark::DoNotOptimize(phi);
    benchmark::DoNotOptimize(right_jacobian_so3(phi));
  }
}
BENCHMARK(BM_RightJacobianSO3);

void BM_PenTipInBuilding(benchmark::State& state) {
  const RigidTransform X_BO(exp_so3(Eigen::Vector3d(0.0, 0.0, 0.4)), Eigen::Vector3d(1.0, 2.0, 0.0));
  const RigidTransform X_OI(exp_so3(Eigen::Vector3d(0.01, -0.02, 0.3)), Eigen::Vector3d(0.5, 0.1, 2.8));
  const RobotExtrinsics extrinsics;
  const RigidTransform X_ST(Eigen::Vector3d(0.002, -0.001, 0.1));
  for (auto _ : state) {
    benchmark::DoNotOptimize(pen_tip_in_building(X_BO, X_OI, extrinsics, X_ST));
  }
}
BENCHMARK(BM_PenTipInBuilding);

}  // namespace
