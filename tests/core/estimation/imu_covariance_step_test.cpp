// The covariance step's two paths (portable pairs, AVX2 quadruples) do the same operations in the same
// order: bit-identical results, and the padding rows stay zero. What the step computes is checked against
// the dense formula in imu_preintegration_test.cpp (StructuredCovarianceEqualsTheDenseFormula), through
// whichever path this processor takes.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "core/estimation/imu_covariance_step.hpp"

namespace plumbline::estimation {
namespace {

constexpr int kStride = kImuCovarianceStride;

struct Covariance {
  double S[9 * kStride] = {};
  double X[6 * kStride] = {};
};

// A symmetric S and any X with zero padding, and a step's inputs of the sizes a 200 Hz sample gives.
struct RandomStep {
  explicit RandomStep(unsigned seed) : rng(seed) {}
  std::mt19937 rng;
  std::normal_distribution<double> normal{0.0, 1.0};
  double D[9];
  double K[9];
  ImuCovarianceStepInputs next() {
    ImuCovarianceStepInputs in;
    const double dt = 0.005;
    for (int i = 0; i < 9; ++i) {
      D[i] = dt * normal(rng);
      K[i] = dt * dt * normal(rng);
    }
    in.D = D;
    in.K = K;
    in.c = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)) * 0.05;
    in.e = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)) * 2.5e-4;
    in.dt = dt;
    in.var_ba = 1e-6 * std::abs(normal(rng));
    in.var_bg = 1e-8 * std::abs(normal(rng));
    in.h_acc = 1e-3 * std::abs(normal(rng));
    in.h_rot = 1e-5 * std::abs(normal(rng));
    in.var_int = 1e-10;
    return in;
  }
  Covariance start() {
    Covariance c;
    for (int j = 0; j < 9; ++j) {
      for (int i = 0; i <= j; ++i) c.S[i + kStride * j] = c.S[j + kStride * i] = 1e-4 * normal(rng);
    }
    for (int j = 0; j < 6; ++j) {
      for (int i = 0; i < 9; ++i) c.X[i + kStride * j] = 1e-5 * normal(rng);
    }
    return c;
  }
};

bool padding_is_zero(const Covariance& c) {
  for (int j = 0; j < 9; ++j) {
    for (int i = 9; i < kStride; ++i) {
      if (c.S[i + kStride * j] != 0.0) return false;
    }
  }
  for (int j = 0; j < 6; ++j) {
    for (int i = 9; i < kStride; ++i) {
      if (c.X[i + kStride * j] != 0.0) return false;
    }
  }
  return true;
}

TEST(ImuCovarianceStep, ThePortablePathKeepsSSymmetricAndThePaddingZero) {
  RandomStep random(7);
  Covariance c = random.start();
  for (int k = 0; k < 400; ++k) {
    imu_covariance_step(random.next(), c.S, c.X, ImuCovariancePath::kPortable);
  }
  EXPECT_TRUE(padding_is_zero(c));
  for (int j = 0; j < 9; ++j) {
    for (int i = 0; i < 9; ++i) EXPECT_EQ(c.S[i + kStride * j], c.S[j + kStride * i]) << i << ", " << j;
  }
}

TEST(ImuCovarianceStep, TheAvx2PathIsBitIdenticalToThePortableOne) {
  if (!imu_covariance_path_available(ImuCovariancePath::kAvx2)) {
    GTEST_SKIP() << "this processor has no AVX2: only the portable path runs here";
  }
  RandomStep random(11);
  Covariance portable = random.start();
  Covariance avx2 = portable;
  for (int k = 0; k < 400; ++k) {
    const ImuCovarianceStepInputs in = random.next();
    imu_covariance_step(in, portable.S, portable.X, ImuCovariancePath::kPortable);
    imu_covariance_step(in, avx2.S, avx2.X, ImuCovariancePath::kAvx2);
    ASSERT_EQ(std::memcmp(portable.S, avx2.S, sizeof(portable.S)), 0) << "S differs after step " << k;
    ASSERT_EQ(std::memcmp(portable.X, avx2.X, sizeof(portable.X)), 0) << "X differs after step " << k;
  }
  EXPECT_TRUE(padding_is_zero(avx2));
}

TEST(ImuCovarianceStep, TheDispatchedStepIsOneOfThePaths) {
  RandomStep random(3);
  Covariance dispatched = random.start();
  Covariance portable = dispatched;
  const ImuCovarianceStepInputs in = random.next();
  imu_covariance_step(in, dispatched.S, dispatched.X);
  imu_covariance_step(in, portable.S, portable.X, ImuCovariancePath::kPortable);
  EXPECT_EQ(std::memcmp(portable.S, dispatched.S, sizeof(portable.S)), 0);
  EXPECT_EQ(std::memcmp(portable.X, dispatched.X, sizeof(portable.X)), 0);
}

}  // namespace
}  // namespace plumbline::estimation
