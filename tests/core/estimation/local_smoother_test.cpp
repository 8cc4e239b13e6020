// The local smoother on synthetic flights: accuracy in O, dropouts, steps on return, rejections.
#include "core/estimation/local_smoother.hpp"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "tests/support/synthetic_flight.hpp"

namespace plumbline::estimation {
namespace {

using plumbline::testing::Interval;
using plumbline::testing::SensorEvent;
using plumbline::testing::SensorNoise;
using plumbline::testing::StreamParams;
using plumbline::testing::SyntheticFlight;

struct RunResult {
  double rms_position = 0.0;
  double max_position = 0.0;
  double max_yaw_deg = 0.0;
  std::vector<std::pair<double, double>> error_over_time;  // (t, |p error|) at each update
  std::vector<std::pair<double, double>> step_at_update;   // (t, |latest after - latest before|)
  int vio_rebases = 0;
};

RunResult run_local(const SyntheticFlight& flight, LocalSmootherParams params, double duration_s = 1e9,
                    bool use_prism = true) {
  LocalSmoother smoother(ImuNoiseParams{}, params, flight.extrinsics());
  RunResult out;
  TimeNs next_update = params.update_period_ns;
  double sum2 = 0.0;
  int n = 0;
  for (const SensorEvent& e : flight.events()) {
    if (to_seconds(e.arrival_ns) > duration_s) break;
    while (e.arrival_ns >= next_update) {
      if (smoother.initialized()) {
        const NavState before = smoother.latest();
        smoother.update();
        const NavState after = smoother.latest();
        out.step_at_update.emplace_back(to_seconds(next_update),
                                        (after.X_OI.translation() - before.X_OI.translation()).norm());
        // The smoother's O is the VIO's frame through its rebases (none with between factors).
        const geometry::RigidTransform truth = smoother.X_rebase() * flight.X_OI(after.t_ns);
        const double err = (after.X_OI.translation() - truth.translation()).norm();
        const Eigen::Matrix3d dR = truth.rotation().transpose() * after.X_OI.rotation();
        out.max_yaw_deg = std::max(out.max_yaw_deg, std::abs(std::atan2(dR(1, 0), dR(0, 0))) * 180.0 / M_PI);
        out.error_over_time.emplace_back(to_seconds(after.t_ns), err);
        sum2 += err * err;
        ++n;
        out.max_position = std::max(out.max_position, err);
      }
      next_update += params.update_period_ns;
    }
    switch (e.kind) {
      case SensorEvent::Kind::kImu:
        smoother.add_imu(e.imu);
        break;
      case SensorEvent::Kind::kVio:
        smoother.add_vio(e.vio);
        break;
      case SensorEvent::Kind::kPrism:
        if (use_prism) smoother.add_prism(e.prism, flight.X_BO(e.prism.t_ns).rotation());
        break;
    }
  }
  out.rms_position = std::sqrt(sum2 / std::max(n, 1));
  out.vio_rebases = smoother.vio_rebases();
  return out;
}

double error_at(const RunResult& r, double t) {
  for (const auto& [tt, e] : r.error_over_time) {
    if (tt >= t) return e;
  }
  return r.error_over_time.back().second;
}

double max_step_between(const RunResult& r, double t0, double t1) {
  double m = 0.0;
  for (const auto& [t, s] : r.step_at_update) {
    if (t >= t0 && t <= t1) m = std::max(m, s);
  }
  return m;
}

TEST(LocalSmoother, NoiseFreeFlightIsTrackedToMicrometers) {
  StreamParams streams;
  streams.duration_s = 10.0;
  streams.noise_free = true;
  const SyntheticFlight flight({}, {}, streams);
  const RunResult r = run_local(flight, LocalSmootherParams{});
  std::printf("noise-free keyframe: rms %.2e m, max %.2e m\n", r.rms_position, r.max_position);
  EXPECT_LT(r.max_position, 1e-4);
}

TEST(LocalSmoother, NoiseFreeFlightWithoutPrismIsTrackedToMicrometers) {
  StreamParams streams;
  streams.duration_s = 10.0;
  streams.noise_free = true;
  const SyntheticFlight flight({}, {}, streams);
  const RunResult r = run_local(flight, LocalSmootherParams{}, 1e9, false);
  std::printf("noise-free keyframe without prism: rms %.2e m, max %.2e m\n", r.rms_position, r.max_position);
  EXPECT_LT(r.max_position, 1e-4);
}

struct DropoutResult {
  RunResult run;
  double prism_growth, vio_growth, step_prism_return, step_vio_return;
};

DropoutResult fly_with_dropouts(VioFactorModel vio_factor) {
  StreamParams streams;
  streams.duration_s = 60.0;
  streams.prism_dropouts = {{20.0, 25.0}};
  streams.vio_dropouts = {{40.0, 42.0}};
  const SyntheticFlight flight({}, {}, streams);
  LocalSmootherParams params;
  params.vio_factor = vio_factor;
  DropoutResult d;
  d.run = run_local(flight, params);
  const RunResult& r = d.run;
  d.prism_growth = error_at(r, 25.0) - error_at(r, 20.0);
  d.vio_growth = error_at(r, 41.99) - error_at(r, 40.0);
  d.step_prism_return = max_step_between(r, 25.0, 26.0);
  d.step_vio_return = max_step_between(r, 42.0, 43.0);
  const char* name = vio_factor == VioFactorModel::kAbsolute ? "absolute" : "between";
  std::printf("keyframe, VIO %s, 60 s: typical step per update with all sensors (10-20 s) max %.3f mm\n", name,
              max_step_between(r, 10.0, 20.0) * 1e3);
  std::printf("  position error in O rms %.2f mm, max %.2f mm, max yaw %.3f deg; %d VIO rebases\n",
              r.rms_position * 1e3, r.max_position * 1e3, r.max_yaw_deg, r.vio_rebases);
  std::printf("  5 s prism dropout: error growth %.2f mm; max step on return %.3f mm\n", d.prism_growth * 1e3,
              d.step_prism_return * 1e3);
  std::printf("  2 s VIO dropout: error growth %.2f mm; max step on return %.3f mm\n", d.vio_growth * 1e3,
              d.step_vio_return * 1e3);
  return d;
}

TEST(LocalSmoother, KeyframeFlightWithTableOneNoise) {
  const DropoutResult d = fly_with_dropouts(VioFactorModel::kAbsolute);
  EXPECT_LT(d.run.rms_position, 5e-3);
  EXPECT_LT(d.run.max_yaw_deg, 0.5);
  EXPECT_LT(d.step_prism_return, 1e-3);
  // The first VIO sample after the 2 s dropout resumes where the state went on the IMU and the prism: the
  // one rebase of the flight, and no step (the 1 mm).
  EXPECT_EQ(d.run.vio_rebases, 1);
  EXPECT_LT(d.step_vio_return, 1e-3);
}

TEST(LocalSmoother, KeyframeFlightWithThePapersVioBetweenFactors) {
  const DropoutResult d = fly_with_dropouts(VioFactorModel::kBetween);
  EXPECT_LT(d.run.rms_position, 5e-3);
  EXPECT_LT(d.run.max_yaw_deg, 0.5);
  EXPECT_LT(d.step_prism_return, 1e-3);
  EXPECT_EQ(d.run.vio_rebases, 0);
  // Known gap of the between factors: the first VIO pair after a 2 s VIO dropout corrects the velocity the
  // prism alone left (about 1.7 cm/s), which moves the window by 8-9 mm at once. Bounded so a regression
  // shows; the absolute model (the default) has no step.
  EXPECT_LT(d.step_vio_return, 10e-3);
}

// A VIO with the mock robot's per-sample white noise (1 mm, 1 mrad): the between factors take each
// sample's noise into two pairs and move the window with it; the absolute factors average it.
TEST(LocalSmoother, AbsoluteVioAveragesTheWhiteNoiseTheBetweenFactorsFollow) {
  SensorNoise noise;
  noise.vio_jitter_translation = 1e-3;
  noise.vio_jitter_rotation = 1e-3;
  StreamParams streams;
  streams.duration_s = 30.0;
  const SyntheticFlight flight({}, noise, streams);
  LocalSmootherParams between;
  between.vio_factor = VioFactorModel::kBetween;
  const RunResult b = run_local(flight, between);
  const RunResult a = run_local(flight, LocalSmootherParams{});
  std::printf("1 mm / 1 mrad VIO white noise: position error in O rms %.2f mm (between), %.2f mm (absolute); "
              "largest step per update %.2f / %.2f mm\n",
              b.rms_position * 1e3, a.rms_position * 1e3, max_step_between(b, 5.0, 30.0) * 1e3,
              max_step_between(a, 5.0, 30.0) * 1e3);
  EXPECT_EQ(a.vio_rebases, 0);
  EXPECT_LT(a.rms_position, 0.6 * b.rms_position);
  EXPECT_LT(max_step_between(a, 5.0, 30.0), 0.5 * max_step_between(b, 5.0, 30.0));
}

// Started in flight (a service restarted while the robot lands): the first velocity is a guess, so the
// first predictions can miss the samples by more than the jump gate; that is no jump of the VIO frame.
TEST(LocalSmoother, StartedInFlightItTakesNoVioSampleForAJump) {
  StreamParams streams;
  streams.duration_s = 20.0;
  const SyntheticFlight flight({}, {}, streams);
  const LocalSmootherParams params;
  LocalSmoother smoother(ImuNoiseParams{}, params, flight.extrinsics());
  // Start where the synthetic flight is fastest (between 5 and 15 s).
  auto speed = [&](TimeNs t) {
    return (flight.truth(t + kNsPerMillisecond).X_BI.translation() - flight.truth(t).X_BI.translation()).norm() / 1e-3;
  };
  TimeNs start = 5 * kNsPerSecond;
  for (TimeNs t = start; t < 15 * kNsPerSecond; t += 10 * kNsPerMillisecond) {
    if (speed(t) > speed(start)) start = t;
  }
  TimeNs next_update = start + params.update_period_ns;
  double max_error_after_2s = 0.0;
  double speed_at_start = -1.0;
  for (const SensorEvent& e : flight.events()) {
    if (e.arrival_ns < start) continue;
    while (e.arrival_ns >= next_update) {
      if (smoother.initialized()) {
        smoother.update();
        const NavState x = smoother.latest();
        if (speed_at_start < 0.0) speed_at_start = speed(x.t_ns);
        if (next_update > start + 2 * kNsPerSecond) {
          const double err = (x.X_OI.translation() - (smoother.X_rebase() * flight.X_OI(x.t_ns)).translation()).norm();
          max_error_after_2s = std::max(max_error_after_2s, err);
        }
      }
      next_update += params.update_period_ns;
    }
    if (e.kind == SensorEvent::Kind::kImu) smoother.add_imu(e.imu);
    if (e.kind == SensorEvent::Kind::kVio) smoother.add_vio(e.vio);
    if (e.kind == SensorEvent::Kind::kPrism) smoother.add_prism(e.prism, flight.X_BO(e.prism.t_ns).rotation());
  }
  std::printf("started in flight at %.2f m/s: %d VIO rebases, error in O after 2 s at most %.2f mm\n", speed_at_start,
              smoother.vio_rebases(), max_error_after_2s * 1e3);
  EXPECT_GT(speed_at_start, 0.3);
  EXPECT_EQ(smoother.vio_rebases(), 0);
  EXPECT_LT(max_error_after_2s, 5e-3);
}

// A relocalization jump of the VIO frame (2 cm, at 30 s): one rebase, no step in the state.
TEST(LocalSmoother, AJumpOfTheVioFrameIsRebasedWithoutAStep) {
  StreamParams streams;
  streams.duration_s = 40.0;
  SyntheticFlight flight({}, {}, streams);
  const LocalSmootherParams params;
  LocalSmoother smoother(ImuNoiseParams{}, params, flight.extrinsics());
  const Eigen::Vector3d jump(0.02, -0.01, 0.005);
  TimeNs next_update = params.update_period_ns;
  double max_step_after_jump = 0.0;
  double max_error = 0.0;
  for (SensorEvent e : flight.events()) {
    while (e.arrival_ns >= next_update) {
      if (smoother.initialized()) {
        const NavState before = smoother.latest();
        smoother.update();
        const NavState after = smoother.latest();
        const double t = to_seconds(next_update);
        if (t > 30.0 && t < 31.0) {
          max_step_after_jump = std::max(max_step_after_jump, (after.X_OI.translation() - before.X_OI.translation()).norm());
        }
        // Before the jump the rebase is the identity; after it, it takes the jump back out.
        const geometry::RigidTransform truth = flight.X_OI(after.t_ns);
        if (t > 5.0) max_error = std::max(max_error, (after.X_OI.translation() - truth.translation()).norm());
      }
      next_update += params.update_period_ns;
    }
    if (e.kind == SensorEvent::Kind::kImu) smoother.add_imu(e.imu);
    if (e.kind == SensorEvent::Kind::kVio) {
      if (to_seconds(e.vio.t_ns) >= 30.0) e.vio.X_OV = geometry::RigidTransform(e.vio.X_OV.rotation(), e.vio.X_OV.translation() + jump);
      smoother.add_vio(e.vio);
    }
    if (e.kind == SensorEvent::Kind::kPrism) smoother.add_prism(e.prism, flight.X_BO(e.prism.t_ns).rotation());
  }
  const Eigen::Vector3d taken_out = smoother.X_rebase().translation();
  std::printf("2.3 cm VIO jump: %d rebase, rebase %.2f %.2f %.2f mm, largest step after it %.3f mm, "
              "largest error in O %.2f mm\n",
              smoother.vio_rebases(), taken_out.x() * 1e3, taken_out.y() * 1e3, taken_out.z() * 1e3,
              max_step_after_jump * 1e3, max_error * 1e3);
  EXPECT_EQ(smoother.vio_rebases(), 1);
  EXPECT_LT((taken_out + jump).norm(), 2e-3);
  EXPECT_LT(max_step_after_jump, 1e-3);
  EXPECT_LT(max_error, 5e-3);
}

// A caller that fell behind (the service's solver thread on a loaded machine) feeds seconds of samples
// before the next update: that update must marginalize the whole backlog at a cost linear in it (in
// chunks; all at once it was a dense eigen-decomposition of the backlog's size, minutes for 8 s and
// gigabytes beyond, which crashed the service) and leave a window of the usual size that keeps tracking.
TEST(LocalSmoother, AnUpdateAfterALongBacklogMarginalizesItAndKeepsTracking) {
  StreamParams streams;
  streams.duration_s = 16.0;
  const SyntheticFlight flight({}, {}, streams);
  const LocalSmootherParams params;
  LocalSmoother smoother(ImuNoiseParams{}, params, flight.extrinsics());
  const TimeNs backlog_from = 4 * kNsPerSecond;
  const TimeNs backlog_to = 12 * kNsPerSecond;
  TimeNs next_update = params.update_period_ns;
  int nodes_before_backlog = 0;
  int nodes_after_backlog = -1;
  int marginalized_at_once = 0;
  double error_after_backlog = -1.0;
  double max_error_after = 0.0;
  for (const SensorEvent& e : flight.events()) {
    while (e.arrival_ns >= next_update) {
      const bool behind = next_update > backlog_from && next_update < backlog_to;
      if (smoother.initialized() && !behind) {
        const SolveReport report = smoother.update();
        const NavState x = smoother.latest();
        const double err = (x.X_OI.translation() - flight.X_OI(x.t_ns).translation()).norm();
        if (next_update <= backlog_from) nodes_before_backlog = std::max(nodes_before_backlog, smoother.num_nodes());
        if (next_update >= backlog_to && nodes_after_backlog < 0) {
          nodes_after_backlog = smoother.num_nodes();
          marginalized_at_once = report.marginalized;
          error_after_backlog = err;
        }
        if (next_update >= backlog_to) max_error_after = std::max(max_error_after, err);
      }
      next_update += params.update_period_ns;
    }
    if (e.kind == SensorEvent::Kind::kImu) smoother.add_imu(e.imu);
    if (e.kind == SensorEvent::Kind::kVio) smoother.add_vio(e.vio);
    if (e.kind == SensorEvent::Kind::kPrism) smoother.add_prism(e.prism, flight.X_BO(e.prism.t_ns).rotation());
  }
  std::printf("8 s backlog: %d nodes marginalized in one update, window %d nodes after (at most %d before), "
              "error %.2f mm right after, max %.2f mm after\n",
              marginalized_at_once, nodes_after_backlog, nodes_before_backlog, error_after_backlog * 1e3,
              max_error_after * 1e3);
  EXPECT_GT(marginalized_at_once, 200);  // the backlog really was one update's work
  EXPECT_LE(nodes_after_backlog, nodes_before_backlog + 2);
  EXPECT_LT(error_after_backlog, 5e-3);
  EXPECT_LT(max_error_after, 5e-3);
}

}  // namespace
}  // namespace plumbline::estimation
