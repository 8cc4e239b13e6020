// The service's estimator state source with its solves on their own thread, against the lock-step source
// on the same synthetic flight; and the IMU history the control thread propagates with.
#include "service/runtime/threaded_estimator_source.hpp"

#include <algorithm>
#include <functional>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "core/estimation/estimator.hpp"
#include "service/runtime/estimator_state_source.hpp"
#include "service/runtime/imu_history.hpp"
#include "tests/support/synthetic_flight.hpp"

namespace plumbline::runtime {
namespace {

using geometry::RigidTransform;
using plumbline::testing::SensorEvent;
using plumbline::testing::StreamParams;
using plumbline::testing::SyntheticFlight;

const RigidTransform kX_ST(Eigen::Vector3d(0.0, 0.0, 0.120));
// Long enough for the closed-form global alignment (it needs the motion after the 4 s take-off) and a
// few seconds of aligned flight.
constexpr double kFlightSeconds = 20.0;

SyntheticFlight make_flight(double duration_s) {
  StreamParams streams;
  streams.duration_s = duration_s;
  streams.seed = 7;
  return SyntheticFlight({}, {}, streams);
}

// The flight's events as the control loop would see them: one batch per IMU sample (200 Hz), each with
// the VIO and prism samples that arrived since the previous one.
void for_each_batch(const SyntheticFlight& flight, const std::function<void(const drivers::SensorBatch&)>& f) {
  drivers::SensorBatch batch;
  for (const SensorEvent& e : flight.events()) {
    if (e.kind == SensorEvent::Kind::kImu && !batch.imu.empty()) {
      f(batch);
      batch.clear();
    }
    if (e.kind == SensorEvent::Kind::kImu) batch.imu.push_back(e.imu);
    if (e.kind == SensorEvent::Kind::kVio) batch.vio.push_back(e.vio);
    if (e.kind == SensorEvent::Kind::kPrism) batch.prism.push_back(e.prism);
  }
  if (!batch.imu.empty()) f(batch);
}

TEST(ImuHistory, PropagationEqualsTheEstimatorsOwn) {
  const SyntheticFlight flight = make_flight(8.0);
  const estimation::EstimatorParams params;
  estimation::Estimator estimator(params, flight.extrinsics());
  ImuHistory history(1000, params.imu.gravity);
  std::optional<estimation::NavState> from;
  int compared = 0;
  double worst_p = 0.0, worst_R = 0.0, worst_v = 0.0;
  for (const SensorEvent& e : flight.events()) {
    if (e.kind == SensorEvent::Kind::kImu) {
      estimator.add_imu(e.imu);
      history.push(e.imu);
    }
    if (e.kind == SensorEvent::Kind::kVio) estimator.add_vio(e.vio);
    if (e.kind == SensorEvent::Kind::kPrism) estimator.add_prism(e.prism);
    if (!estimator.initialized()) continue;
    // Optimize only every 0.5 s: in between, latest() is the newest node carried by the IMU, so the
    // state taken right after an update and carried by the history must equal it (to rounding: the
    // keyframe smoother may start a node in between, predicted by its preintegration).
    if (e.kind == SensorEvent::Kind::kImu && (!from || e.imu.t_ns - from->t_ns >= 500'000'000)) {
      estimator.update_local(e.imu.t_ns);
      from = estimator.latest();
      continue;
    }
    if (!from || e.kind != SensorEvent::Kind::kImu) continue;
    estimation::NavState x = *from;
    ASSERT_TRUE(history.propagate_to_newest(x));
    const estimation::NavState want = estimator.latest();
    ASSERT_EQ(x.t_ns, want.t_ns);
    worst_p = std::max(worst_p, (x.X_OI.translation() - want.X_OI.translation()).norm());
    worst_R = std::max(worst_R, (x.X_OI.rotation() - want.X_OI.rotation()).norm());
    worst_v = std::max(worst_v, (x.v_OI_O - want.v_OI_O).norm());
    ++compared;
  }
  std::printf("history against latest(): %d states, worst %.3g m, %.3g (rotation), %.3g m/s\n", compared, worst_p,
              worst_R, worst_v);
  EXPECT_GT(compared, 800);
  EXPECT_LT(worst_p, 1e-9);
  EXPECT_LT(worst_R, 1e-9);
  EXPECT_LT(worst_v, 1e-9);
}

TEST(ImuHistory, ReportsAStateOlderThanItsSamples) {
  ImuHistory history(4, 9.81);
  for (int k = 0; k < 10; ++k) {
    ImuSample s;
    s.t_ns = k * 5'000'000;
    s.accel_I = Eigen::Vector3d(0.0, 0.0, 9.81);
    history.push(s);
  }
  EXPECT_EQ(history.size(), 4u);
  estimation::NavState old;
  old.t_ns = 20'000'000;  // before the oldest kept sample (30 ms)
  old.X_OI = RigidTransform(Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_FALSE(history.propagate_to_newest(old));
  EXPECT_EQ(old.t_ns, 20'000'000);
  estimation::NavState kept = old;
  kept.t_ns = 32'000'000;
  ASSERT_TRUE(history.propagate_to_newest(kept));
  EXPECT_EQ(kept.t_ns, 45'000'000);
  // At rest the specific force cancels gravity: nothing moves.
  EXPECT_NEAR((kept.X_OI.translation() - Eigen::Vector3d(1.0, 2.0, 3.0)).norm(), 0.0, 1e-12);
  ImuSample repeated;
  repeated.t_ns = 45'000'000;
  history.push(repeated);
  EXPECT_EQ(history.newest().accel_I.z(), 9.81);
}

// Waiting for the solver after every batch, the threaded source is the lock-step source (to rounding:
// two Estimator instances need not round alike in Ceres's dynamic-size linear algebra).
TEST(ThreadedEstimatorSource, FlushedAfterEveryBatchItEqualsTheLockStepSource) {
  const SyntheticFlight flight = make_flight(kFlightSeconds);
  const estimation::EstimatorParams params;
  EstimatorStateSource lockstep(params, flight.extrinsics());
  ThreadedEstimatorSource threaded(params, flight.extrinsics());
  int aligned = 0;
  for_each_batch(flight, [&](const drivers::SensorBatch& batch) {
    const TimeNs t = batch.imu.back().t_ns;
    lockstep.add(batch);
    const StateEstimate want = lockstep.estimate(t, kX_ST);
    threaded.add(batch);
    threaded.flush();
    const StateEstimate got = threaded.estimate(t, kX_ST);
    ASSERT_EQ(got.initialized, want.initialized) << "at " << to_seconds(t) << " s";
    ASSERT_EQ(got.healthy, want.healthy) << "at " << to_seconds(t) << " s";
    ASSERT_LT((got.X_OI.translation() - want.X_OI.translation()).norm(), 1e-9) << "at " << to_seconds(t) << " s";
    ASSERT_LT((got.X_OI.rotation() - want.X_OI.rotation()).norm(), 1e-9);
    ASSERT_LT((got.v_OI_O - want.v_OI_O).norm(), 1e-9);
    ASSERT_LT((got.X_BO.translation() - want.X_BO.translation()).norm(), 1e-9);
    ASSERT_LT((got.X_BO.rotation() - want.X_BO.rotation()).norm(), 1e-9);
    ASSERT_NEAR(got.sigma_yaw_BO, want.sigma_yaw_BO, 1e-9 * want.sigma_yaw_BO);
    ASSERT_NEAR(got.sigma_p_BT_xy, want.sigma_p_BT_xy, 1e-9 * want.sigma_p_BT_xy);
    aligned += want.initialized;
  });
  EXPECT_GT(aligned, 200) << "the global graph never aligned: the comparison covers only the local part";
  EXPECT_GT(threaded.stats().batches, 2000u);
}

// Free running, as in the service: the solver takes batches as it can, and the control thread carries
// the newest published state by the IMU. The test feeds faster than real time, so it lets the solver
// fall behind by up to 100 ms of sensor time (20 cycles, three local periods) and then waits for it.
// The pen tip differs from the lock-step one only by when each solve ran (with which samples) and the
// IMU carrying the state meanwhile: measured median 0.32 mm, p90 0.64 mm, worst 2.0 mm just after the
// alignment, the size of the estimate's own wander between solves. The estimate is never judged stale.
TEST(ThreadedEstimatorSource, FreeRunningItTracksTheLockStepSource) {
  const SyntheticFlight flight = make_flight(kFlightSeconds);
  const estimation::EstimatorParams params;
  EstimatorStateSource lockstep(params, flight.extrinsics());
  ThreadedEstimatorSource threaded(params, flight.extrinsics());
  double worst_mm = 0.0;
  int compared = 0, unhealthy = 0, waits = 0;
  double worst_t = 0.0;
  std::vector<double> diffs;
  for_each_batch(flight, [&](const drivers::SensorBatch& batch) {
    const TimeNs t = batch.imu.back().t_ns;
    lockstep.add(batch);
    const StateEstimate want = lockstep.estimate(t, kX_ST);
    threaded.add(batch);
    const StateEstimate got = threaded.estimate(t, kX_ST);
    const TimeNs published = threaded.stats().published_t_ns;
    if (published >= 0 && t - published > 100'000'000) {
      threaded.flush();
      ++waits;
    }
    if (!want.initialized || !got.initialized) return;
    ++compared;
    unhealthy += got.healthy != want.healthy;
    const Eigen::Vector3d d = (got.X_BO * got.X_OI * flight.extrinsics().X_IS * kX_ST).translation() -
                              (want.X_BO * want.X_OI * flight.extrinsics().X_IS * kX_ST).translation();
    if (1e3 * d.norm() > worst_mm) {
      worst_mm = 1e3 * d.norm();
      worst_t = to_seconds(t);
    }
    diffs.push_back(1e3 * d.norm());
  });
  threaded.flush();
  ASSERT_GT(compared, 200);
  std::sort(diffs.begin(), diffs.end());
  const double median_mm = diffs[diffs.size() / 2], p90_mm = diffs[diffs.size() * 9 / 10];
  std::printf("free running: %d aligned cycles, pen-tip difference median %.3f mm, p90 %.3f mm, worst %.3f mm at "
              "%.2f s; health differs in %d; waited for the solver %d times\n",
              compared, median_mm, p90_mm, worst_mm, worst_t, unhealthy, waits);
  EXPECT_EQ(unhealthy, 0);
  EXPECT_LT(median_mm, 0.5);
  EXPECT_LT(p90_mm, 1.0);
  EXPECT_LT(worst_mm, 3.0);
}

// Feeds the flight batch by batch, flushed, with the last IMU sample of batch `corrupt_at` infinite (a
// corrupt sensor sample); `before_batch` runs before batch `at` is added.
void feed_with_a_corrupt_sample(const SyntheticFlight& flight, ThreadedEstimatorSource& threaded, int corrupt_at,
                                int at = -1, const std::function<void()>& before_batch = {}) {
  int n = 0;
  for_each_batch(flight, [&](const drivers::SensorBatch& batch) {
    drivers::SensorBatch b = batch;
    if (++n == corrupt_at) b.imu.back().accel_I.x() = std::numeric_limits<double>::infinity();
    if (n == at && before_batch) before_batch();
    threaded.add(b);
    threaded.flush();
  });
}

// A diverging estimator (here driven to it by a corrupt IMU sample, infinite, which the estimator takes
// as it comes) must not take the service with it: Ceres aborts the process on a non-finite parameter block,
// so the estimator stops at its finiteness checks with an exception, the solver thread reports the
// failure, and the state is unhealthy ("the estimator failed": the sequencer lands).
TEST(ThreadedEstimatorSource, ADivergingEstimatorFailsWithoutTakingTheProcessDown) {
  const SyntheticFlight flight = make_flight(8.0);
  ThreadedEstimatorSource threaded(estimation::EstimatorParams{}, flight.extrinsics());
  feed_with_a_corrupt_sample(flight, threaded, 1000);
  const StateEstimate s = threaded.estimate(0, kX_ST);
  EXPECT_FALSE(s.healthy);
  ASSERT_NE(s.problem, nullptr);
  EXPECT_STREQ(s.problem, "the estimator failed");
  EXPECT_NE(threaded.stats().failure.find("not finite"), std::string::npos) << threaded.stats().failure;
}

// After a failure, restart() starts a fresh estimator on the samples that follow: healthy again.
TEST(ThreadedEstimatorSource, ARestartAfterAFailureIsHealthyAgain) {
  const SyntheticFlight flight = make_flight(8.0);
  ThreadedEstimatorSource threaded(estimation::EstimatorParams{}, flight.extrinsics());
  bool failed_before_restart = false;
  feed_with_a_corrupt_sample(flight, threaded, 100, 300, [&] {
    failed_before_restart = !threaded.stats().failure.empty();
    threaded.restart(0.3);
  });
  EXPECT_TRUE(failed_before_restart);
  const StateEstimate s = threaded.estimate(0, kX_ST);
  EXPECT_TRUE(s.healthy) << (s.problem ? s.problem : "");
  EXPECT_EQ(threaded.stats().restarts, 1u);
  EXPECT_TRUE(threaded.stats().failure.empty());
}

}  // namespace
}  // namespace plumbline::runtime
