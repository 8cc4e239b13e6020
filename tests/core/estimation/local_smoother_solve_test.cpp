// The local smoother's dedicated solve (LocalSolver::kBlockCholesky) against ceres::Solve on the same
// problem: two smoothers fed the same synthetic flight (Table 1 noise, prism outliers for the Cauchy loss,
// late, duplicate and too-old samples for the rejection counters), one solving with each; after every
// update their windows must agree to 1e-9 with the same iterations, convergence and marginalization.
#include "core/estimation/local_smoother.hpp"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "core/geometry/so3.hpp"
#include "tests/support/synthetic_flight.hpp"

namespace plumbline::estimation {
namespace {

using plumbline::testing::SensorEvent;
using plumbline::testing::StreamParams;
using plumbline::testing::SyntheticFlight;

struct Difference {
  double rotation = 0.0;  // rad
  double position = 0.0;  // m
  double velocity = 0.0;  // m/s
  double bias = 0.0;      // mixed units, as the state
  double max() const { return std::max({rotation, position, velocity, bias}); }
};

Difference compare(const std::vector<NavState>& a, const std::vector<NavState>& b) {
  Difference d;
  EXPECT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    EXPECT_EQ(a[i].t_ns, b[i].t_ns);
    const Eigen::Matrix3d dR = a[i].X_OI.rotation().transpose() * b[i].X_OI.rotation();
    d.rotation = std::max(d.rotation, geometry::log_so3(dR).norm());
    d.position = std::max(d.position, (a[i].X_OI.translation() - b[i].X_OI.translation()).norm());
    d.velocity = std::max(d.velocity, (a[i].v_OI_O - b[i].v_OI_O).norm());
    d.bias = std::max(d.bias, (a[i].bias.vector() - b[i].bias.vector()).cwiseAbs().maxCoeff());
  }
  return d;
}

struct Outcome {
  Difference worst;
  int updates = 0;
  int marginalizations = 0;
  double first_window_bias = 0.0;
};

Outcome run_both(LocalGraphMode mode, int max_iterations, double duration_s,
                 VioFactorModel vio_factor = LocalSmootherParams{}.vio_factor) {
  StreamParams streams;
  streams.duration_s = duration_s;
  streams.prism_outlier_times = {1.4, 2.3};
  const SyntheticFlight flight({}, {}, streams);
  LocalSmootherParams params;
  params.mode = mode;
  params.vio_factor = vio_factor;
  params.max_iterations = max_iterations;
  params.solver = LocalSolver::kCeres;
  LocalSmoother ceres_smoother(ImuNoiseParams{}, params, flight.extrinsics());
  params.solver = LocalSolver::kBlockCholesky;
  LocalSmoother chain_smoother(ImuNoiseParams{}, params, flight.extrinsics());
  LocalSmoother* both[2] = {&ceres_smoother, &chain_smoother};

  Outcome out;
  TimeNs next_update = params.update_period_ns;
  int count[3] = {0, 0, 0};
  for (const SensorEvent& e : flight.events()) {
    while (e.arrival_ns >= next_update) {
      if (ceres_smoother.initialized()) {
        const SolveReport a = ceres_smoother.update();
        const SolveReport b = chain_smoother.update();
        EXPECT_EQ(a.iterations, b.iterations) << "update at " << to_seconds(next_update) << " s";
        EXPECT_EQ(a.converged, b.converged) << "update at " << to_seconds(next_update) << " s";
        EXPECT_EQ(a.marginalized, b.marginalized);
        EXPECT_EQ(a.nodes, b.nodes);
        out.marginalizations += a.marginalized > 0 ? 1 : 0;
        const Difference d = compare(ceres_smoother.window(), chain_smoother.window());
        out.worst.rotation = std::max(out.worst.rotation, d.rotation);
        out.worst.position = std::max(out.worst.position, d.position);
        out.worst.velocity = std::max(out.worst.velocity, d.velocity);
        // The first window's accelerometer bias is barely observable (little motion yet, only the turn-on
        // prior): there both solves carry rounding of up to 2e-9 m/s^2 (measured), 1e-8 of its sigma.
        if (next_update > params.window_ns) {
          out.worst.bias = std::max(out.worst.bias, d.bias);
        } else {
          out.first_window_bias = std::max(out.first_window_bias, d.bias);
        }
        ++out.updates;
      }
      next_update += params.update_period_ns;
    }
    const int seen = ++count[static_cast<int>(e.kind)];
    for (LocalSmoother* s : both) {
      switch (e.kind) {
        case SensorEvent::Kind::kImu:
          s->add_imu(e.imu);
          if (seen % 97 == 0) {  // out of order
            ImuSample old = e.imu;
            old.t_ns -= kNsPerMillisecond;
            s->add_imu(old);
          }
          break;
        case SensorEvent::Kind::kVio:
          s->add_vio(e.vio);
          if (seen % 11 == 0) s->add_vio(e.vio);  // duplicate
          break;
        case SensorEvent::Kind::kPrism: {
          const Eigen::Matrix3d R_BO = flight.X_BO(e.prism.t_ns).rotation();
          s->add_prism(e.prism, R_BO);
          if (seen % 7 == 0) {  // a second old
            PrismSample old = e.prism;
            old.t_ns -= kNsPerSecond;
            s->add_prism(old, R_BO);
          }
          break;
        }
      }
    }
  }
  EXPECT_EQ(ceres_smoother.rejected(), chain_smoother.rejected());
  EXPECT_GT(ceres_smoother.rejected()[static_cast<int>(RejectReason::kTooOld)], 0);
  EXPECT_GT(ceres_smoother.rejected()[static_cast<int>(RejectReason::kDuplicate)], 0);
  EXPECT_GT(ceres_smoother.rejected()[static_cast<int>(RejectReason::kOutOfOrderImu)], 0);
  // The same cost at the end, evaluated by Ceres on each smoother's own problem.
  double cost_a = 0.0;
  double cost_b = 0.0;
  ceres_smoother.problem().Evaluate(ceres::Problem::EvaluateOptions(), &cost_a, nullptr, nullptr, nullptr);
  chain_smoother.problem().Evaluate(ceres::Problem::EvaluateOptions(), &cost_b, nullptr, nullptr, nullptr);
  EXPECT_NEAR(cost_a, cost_b, 1e-9 * std::max(1.0, cost_a));
  return out;
}

void expect_equal(const Outcome& o, const char* what) {
  std::printf("%s: %d updates, %d with marginalization; largest difference: rotation %.2e rad, position %.2e m, "
              "velocity %.2e m/s, bias %.2e (first window %.2e)\n",
              what, o.updates, o.marginalizations, o.worst.rotation, o.worst.position, o.worst.velocity, o.worst.bias,
              o.first_window_bias);
  EXPECT_GT(o.updates, 60);
  EXPECT_GT(o.marginalizations, 30);
  EXPECT_LT(o.worst.max(), 1e-9);
  EXPECT_LT(o.first_window_bias, 1e-8);
}

TEST(LocalSmootherSolve, KeyframeModeEqualsCeres) {
  expect_equal(run_both(LocalGraphMode::kKeyframe, LocalSmootherParams{}.max_iterations, 3.0), "keyframe");
}

TEST(LocalSmootherSolve, KeyframeModeWithVioBetweenFactorsEqualsCeres) {
  expect_equal(run_both(LocalGraphMode::kKeyframe, LocalSmootherParams{}.max_iterations, 3.0, VioFactorModel::kBetween),
               "keyframe, VIO between factors");
}

TEST(LocalSmootherSolve, PaperModeEqualsCeres) {
  // As the paper configuration runs it: one node per IMU sample, VIO between factors.
  expect_equal(run_both(LocalGraphMode::kPaper, LocalSmootherParams{}.max_iterations, 3.0, VioFactorModel::kBetween),
               "paper");
}

TEST(LocalSmootherSolve, RunToConvergenceEqualsCeres) {
  // Ceres's function tolerance ends these solves (and leaves the last candidate untaken).
  expect_equal(run_both(LocalGraphMode::kKeyframe, 20, 3.0), "keyframe, 20 iterations");
}

}  // namespace
}  // namespace plumbline::estimation
