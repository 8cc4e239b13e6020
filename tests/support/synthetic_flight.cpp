#include "tests/support/synthetic_flight.hpp"

#include <algorithm>
#include <cmath>

#include "core/geometry/so3.hpp"

namespace plumbline::testing {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

double smoothstep5(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * x * (10.0 - 15.0 * x + 6.0 * x * x);
}

Matrix3d rotation_rpy(const Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy.z(), Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy.y(), Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy.x(), Vector3d::UnitX()))
      .toRotationMatrix();
}

constexpr double kTwoPi = 2.0 * M_PI;

}  // namespace

Vector3d SyntheticTrajectory::position(double t) const {
  // Warped time: after stop_time the pattern decelerates smoothly to a standstill (time constant 2 s).
  const double D = 2.0;
  const double tau = t < p_.stop_time ? t : p_.stop_time + D * (1.0 - std::exp(-(t - p_.stop_time) / D));
  const double up = smoothstep5(tau / p_.takeoff_duration);
  const double s = std::max(0.0, tau - p_.takeoff_duration);
  const double blend = smoothstep5(s / 4.0);
  return p_.home_B + Vector3d(blend * p_.amplitude.x() * std::sin(kTwoPi * p_.frequency.x() * s),
                              blend * p_.amplitude.y() * std::sin(kTwoPi * p_.frequency.y() * s),
                              up * p_.hover_height);
}

Vector3d SyntheticTrajectory::rpy(double t) const {
  const double D = 2.0;
  const double tau = t < p_.stop_time ? t : p_.stop_time + D * (1.0 - std::exp(-(t - p_.stop_time) / D));
  return Vector3d(p_.tilt_amplitude * std::sin(kTwoPi * 0.11 * tau), p_.tilt_amplitude * std::sin(kTwoPi * 0.07 * tau),
                  p_.initial_yaw + p_.yaw_amplitude * std::sin(kTwoPi * p_.yaw_frequency * tau));
}

TruthSample SyntheticTrajectory::at(double t) const {
  // Derivatives by central differences of the analytic path: h = 1e-3 s keeps truncation (h^2 p''''/12)
  // and rounding (1e-16 / h^2) both below 1e-9 m/s^2.
  const double h = 1e-3;
  TruthSample s;
  const Vector3d p = position(t);
  const Vector3d pp = position(t + h);
  const Vector3d pm = position(t - h);
  s.X_BI = geometry::RigidTransform(rotation_rpy(rpy(t)), p);
  s.v_BI_B = (pp - pm) / (2.0 * h);
  s.a_BI_B = (pp - 2.0 * p + pm) / (h * h);
  const Matrix3d Rp = rotation_rpy(rpy(t + h));
  const Matrix3d Rm = rotation_rpy(rpy(t - h));
  s.w_BI_I = geometry::log_so3(Rm.transpose() * Rp) / (2.0 * h);
  return s;
}

SyntheticFlight::SyntheticFlight(const TrajectoryParams& trajectory, const SensorNoise& noise,
                                 const StreamParams& streams, const geometry::RobotExtrinsics& extrinsics)
    : trajectory_(trajectory), extrinsics_(extrinsics) {
  std::mt19937_64 rng(streams.seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const double k = streams.noise_free ? 0.0 : 1.0;  // noise-free: no noise, biases or drift of O
  auto gauss3 = [&](double sigma) -> Vector3d { return Vector3d(normal(rng), normal(rng), normal(rng)) * (sigma * k); };

  // Drift of O on a 0.1 s grid from t = 0 (zero there: the first VIO sample at t = 0 defines O).
  const double grid = 0.1;
  const int n_grid = static_cast<int>(std::ceil(streams.duration_s / grid)) + 2;
  drift_yaw_.assign(n_grid, 0.0);
  drift_p_.assign(n_grid, Vector3d::Zero());
  for (int i = 1; i < n_grid; ++i) {
    drift_yaw_[i] = drift_yaw_[i - 1] + k * noise.drift_yaw_rate * grid + k * noise.drift_yaw_walk * std::sqrt(grid) * normal(rng);
    drift_p_[i] = drift_p_[i - 1] + k * noise.drift_translation_rate * grid + gauss3(noise.drift_translation_walk * std::sqrt(grid));
    drift_p_[i].z() = 0.0;
  }
  first_vio_ns_ = 0;
  X_BO0_ = trajectory_.at(0.0).X_BI * extrinsics_.X_IV;

  const Vector3d g_B(0.0, 0.0, -9.81);
  // IMU.
  const double dt = 1.0 / streams.imu_rate_hz;
  Vector3d ba = k * noise.accel_bias;
  Vector3d bg = k * noise.gyro_bias;
  const int n_imu = static_cast<int>(streams.duration_s * streams.imu_rate_hz);
  for (int i = 0; i <= n_imu; ++i) {
    const TimeNs t = from_seconds(i * dt);
    const TruthSample mid = trajectory_.at(i * dt + 0.5 * dt);
    SensorEvent e;
    e.kind = SensorEvent::Kind::kImu;
    e.arrival_ns = t;
    e.imu.t_ns = t;
    e.imu.accel_I = mid.X_BI.rotation().transpose() * (mid.a_BI_B - g_B) + ba +
                    gauss3(noise.accel_noise_density / std::sqrt(dt));
    e.imu.gyro_I = mid.w_BI_I + bg + gauss3(noise.gyro_noise_density / std::sqrt(dt));
    ba += gauss3(noise.accel_bias_random_walk * std::sqrt(dt));
    bg += gauss3(noise.gyro_bias_random_walk * std::sqrt(dt));
    events_.push_back(e);
  }
  // VIO.
  const int n_vio = static_cast<int>(streams.duration_s * streams.vio_rate_hz);
  for (int i = 0; i <= n_vio; ++i) {
    const double ts = i / streams.vio_rate_hz;
    const geometry::RigidTransform jitter(geometry::exp_so3(gauss3(noise.vio_jitter_rotation)),
                                          gauss3(noise.vio_jitter_translation));
    bool dropped = false;
    for (const Interval& d : streams.vio_dropouts) dropped = dropped || d.contains(ts);
    if (dropped) continue;
    const TimeNs t = from_seconds(ts);
    SensorEvent e;
    e.kind = SensorEvent::Kind::kVio;
    e.arrival_ns = from_seconds(ts + streams.vio_latency_s);
    e.vio.t_ns = t;
    e.vio.X_OV = X_BO(t).inverse() * trajectory_.at(ts).X_BI * extrinsics_.X_IV * (i == 0 ? geometry::RigidTransform() : jitter);
    events_.push_back(e);
  }
  // Prism, irregular timing.
  std::vector<bool> outlier_used(streams.prism_outlier_times.size(), false);
  for (double ts = 0.5 / streams.prism_rate_hz; ts < streams.duration_s;
       ts += (1.0 + noise.prism_period_jitter * uniform(rng)) / streams.prism_rate_hz) {
    const Vector3d p_BP = trajectory_.at(ts).X_BI * extrinsics_.p_IP;
    const double range = (p_BP - noise.station_B).norm();
    const Vector3d noisy = p_BP + gauss3(noise.prism_sigma + noise.prism_sigma_per_meter * range);
    bool dropped = false;
    for (const Interval& d : streams.prism_dropouts) dropped = dropped || d.contains(ts);
    if (dropped) continue;
    SensorEvent e;
    e.kind = SensorEvent::Kind::kPrism;
    e.arrival_ns = from_seconds(ts + streams.prism_latency_s);
    e.prism.t_ns = from_seconds(ts);
    e.prism.p_BP = noisy;
    for (std::size_t j = 0; j < streams.prism_outlier_times.size(); ++j) {
      if (!outlier_used[j] && ts >= streams.prism_outlier_times[j]) {
        outlier_used[j] = true;
        e.prism.p_BP += streams.outlier_offset;
        e.outlier = true;
      }
    }
    events_.push_back(e);
  }
  std::stable_sort(events_.begin(), events_.end(), [](const SensorEvent& a, const SensorEvent& b) {
    if (a.arrival_ns != b.arrival_ns) return a.arrival_ns < b.arrival_ns;
    return static_cast<int>(a.kind) < static_cast<int>(b.kind);
  });
}

geometry::RigidTransform SyntheticFlight::X_BO(TimeNs t) const {
  const double grid = 0.1;
  const double x = std::clamp(to_seconds(t) / grid, 0.0, static_cast<double>(drift_yaw_.size() - 2));
  const auto i = static_cast<std::size_t>(x);
  const double f = x - static_cast<double>(i);
  const double yaw = (1.0 - f) * drift_yaw_[i] + f * drift_yaw_[i + 1];
  const Vector3d p = (1.0 - f) * drift_p_[i] + f * drift_p_[i + 1];
  return X_BO0_ * geometry::RigidTransform(Eigen::AngleAxisd(yaw, Vector3d::UnitZ()).toRotationMatrix(), p);
}

}  // namespace plumbline::testing
