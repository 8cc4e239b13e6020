#pragma once
// Seeded random numbers for the mock robot. Each subsystem draws from its own stream, derived from the
// scenario's seed and a fixed stream id, so adding draws in one model never shifts another's sequence and
// a seed reproduces a run bit for bit (same binary, same standard library).

#include <cmath>
#include <cstdint>
#include <random>

namespace plumbline::drivers::sim {

/// Stream ids: one per subsystem (never renumber: that would change every seeded run).
enum class RandomStream : std::uint64_t {
  kDisturbance = 1,
  kImu = 2,
  kVio = 3,
  kPrism = 4,
  kTool = 5,
  kDepth = 6,
  kPen = 7,
  kExtrinsics = 8,
  kTiming = 9,
  kRenderer = 10,
};

class Random {
 public:
  Random(std::uint64_t seed, RandomStream stream) : rng_(mix(seed, static_cast<std::uint64_t>(stream))) {}

  /// Standard normal.
  double normal() { return normal_(rng_); }
  double normal(double sigma) { return sigma * normal_(rng_); }
  /// Uniform in [0, 1).
  double uniform() { return uniform_(rng_); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform_(rng_); }
  /// Exponential with the given mean.
  double exponential(double mean) { return -mean * std::log1p(-uniform_(rng_)); }
  bool bernoulli(double p) { return uniform_(rng_) < p; }

 private:
  // SplitMix64 finalizer: decorrelates neighbouring seeds and stream ids.
  static std::uint64_t mix(std::uint64_t seed, std::uint64_t stream) {
    std::uint64_t z = seed * 0x9E3779B97F4A7C15ULL + stream * 0xBF58476D1CE4E5B9ULL + 0x94D049BB133111EBULL;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }

  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
};

/// Ornstein-Uhlenbeck process per axis with stationary std sigma_i and correlation time tau, advanced by
/// its exact discretization x_{k+1} = a x_k + sigma_i sqrt(1 - a^2) n_k, a = exp(-dt/tau): stable and
/// unbiased for any step. Starts from its stationary distribution.
class OrnsteinUhlenbeck3 {
 public:
  OrnsteinUhlenbeck3(double sigma, double tau, double dt, Random& random)
      : OrnsteinUhlenbeck3(sigma, sigma, sigma, tau, dt, random) {}
  OrnsteinUhlenbeck3(double sigma_x, double sigma_y, double sigma_z, double tau, double dt, Random& random)
      : a_(std::exp(-dt / tau)) {
    const double sigma[3] = {sigma_x, sigma_y, sigma_z};
    for (int i = 0; i < 3; ++i) {
      b_[i] = sigma[i] * std::sqrt(1.0 - a_ * a_);
      x_[i] = random.normal(sigma[i]);
    }
  }
  const double* step(Random& random) {
    for (int i = 0; i < 3; ++i) x_[i] = a_ * x_[i] + b_[i] * random.normal();
    return x_;
  }
  const double* value() const { return x_; }

 private:
  double a_;
  double b_[3] = {0.0, 0.0, 0.0};
  double x_[3] = {0.0, 0.0, 0.0};
};

}  // namespace plumbline::drivers::sim
