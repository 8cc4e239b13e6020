#pragma once
// The local smoother's nodes and the IMU links between them, shared by local_smoother.cpp and the
// dedicated solve (local_smoother_solve.cpp); private to the smoother.

#include <memory>

#include <ceres/problem.h>

#include "core/estimation/imu_preintegration.hpp"
#include "core/estimation/local_factors.hpp"
#include "core/estimation/local_smoother.hpp"
#include "core/estimation/state_blocks.hpp"

namespace plumbline::estimation {

struct LocalSmoother::Link {
  Node* to = nullptr;
  std::unique_ptr<ImuPreintegration> pre;
  ImuFactor* factor = nullptr;
  BiasRandomWalkFactor* bias_factor = nullptr;
  ceres::ResidualBlockId imu_id = nullptr;
  ceres::ResidualBlockId bias_id = nullptr;
};

struct LocalSmoother::Node {
  TimeNs t_ns = 0;
  int index = 0;  // position in the window, set by the dedicated solve
  double pose[kPoseSize] = {0, 0, 0, 1, 0, 0, 0};
  double vel[kVelocitySize] = {0, 0, 0};
  double bias[kBiasSize] = {0, 0, 0, 0, 0, 0};
  std::unique_ptr<Link> next;
};

}  // namespace plumbline::estimation
