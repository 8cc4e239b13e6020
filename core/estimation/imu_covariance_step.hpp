#pragma once
// One sample's step of the preintegrated covariance (ImuPreintegration, Forster Eq. 62-63 extended by the
// bias random walk), with the rotation error on the left, as a SIMD kernel over whole columns.
//
// S is the increments' 9 x 9 block (rotation, velocity, position; both triangles), X their 9 x 6 cross
// covariance with [accelerometer, gyroscope] bias, both column-major with kImuCovarianceStride rows a
// column (rows 9.. zero padding, so a column is whole packets of 2 or 4 doubles); the bias blocks are
// var_ba I and var_bg I. The derivation is in imu_preintegration.cpp, where the inputs are computed.
//
// Two paths compute it: a portable one on pairs of doubles (SSE2, NEON, or scalar code elsewhere) and, on
// x86-64 processors with AVX2, the same operations on quadruples. Both do every floating-point operation
// in the same order (no contraction into fused multiply-adds: the build is ISO C++, -ffp-contract=off), so
// they give bit-identical results (tests/core/estimation/imu_covariance_step_test.cpp); the faster one
// available is chosen once, at the first call.

#include <Eigen/Core>

namespace plumbline::estimation {

inline constexpr int kImuCovarianceStride = 12;

struct ImuCovarianceStepInputs {
  const double* D =
      nullptr;  // 3 x 3 column-major: -dR Jl dt (accelerometer bias into velocity, gyro into rotation)
  const double* K = nullptr;  // 3 x 3 column-major: -dR N dt^2 (accelerometer bias into position)
  Eigen::Vector3d c = Eigen::Vector3d::Zero();  // D a: minus this step's velocity increment in i
  Eigen::Vector3d e = Eigen::Vector3d::Zero();  // K a: minus this step's position increment in i
  double dt = 0.0;
  double var_ba = 0.0;  // the bias blocks before the step
  double var_bg = 0.0;
  double h_acc = 0.0;    // (var_ba + var_a) / 2, var_a the accelerometer's white-noise variance of the step
  double h_rot = 0.0;    // (var_bg + var_g) / 2
  double var_int = 0.0;  // integration noise on position
};

enum class ImuCovariancePath { kPortable, kAvx2 };

/// Whether this processor runs `path`.
bool imu_covariance_path_available(ImuCovariancePath path);

/// The step in place on S (9 columns) and X (6 columns), by the fastest path available.
void imu_covariance_step(const ImuCovarianceStepInputs& in, double* S, double* X);

/// The step by `path` (which must be available): for the test that compares them.
void imu_covariance_step(const ImuCovarianceStepInputs& in, double* S, double* X, ImuCovariancePath path);

}  // namespace plumbline::estimation
