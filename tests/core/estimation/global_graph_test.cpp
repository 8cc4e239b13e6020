// The global graph's marginal covariance (block elimination along the chain, pseudo-inverse standing
// still) against Ceres's own ceres::Covariance with DENSE_SVD, on a moving flight (full rank) and with
// the robot standing still under an uninformative prior (rank-deficient).
#include "core/estimation/global_graph.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <Eigen/SVD>
#include <ceres/covariance.h>
#include <ceres/crs_matrix.h>
#include <ceres/solver.h>
#include <gtest/gtest.h>

#include "tests/support/synthetic_flight.hpp"

namespace plumbline::estimation {
namespace {

using plumbline::testing::SensorEvent;
using plumbline::testing::StreamParams;
using plumbline::testing::SyntheticFlight;
using plumbline::testing::TrajectoryParams;

Matrix6 ceres_dense_svd_covariance(GlobalGraph& graph) {
  double* newest = graph.newest_pose_block();
  ceres::Covariance::Options options;
  options.algorithm_type = ceres::DENSE_SVD;
  options.null_space_rank = -1;
  ceres::Covariance covariance(options);
  const std::vector<std::pair<const double*, const double*>> blocks = {{newest, newest}};
  EXPECT_TRUE(covariance.Compute(blocks, &graph.problem()));
  Eigen::Matrix<double, 6, 6, Eigen::RowMajor> C;
  covariance.GetCovarianceBlockInTangentSpace(newest, newest, C.data());
  return C;
}

// Smallest singular value of the window's Jacobian over its largest (Ceres's DENSE_SVD drops those
// below 1e-7, which makes its covariance a pseudo-inverse).
double singular_value_ratio(ceres::Problem& problem) {
  ceres::CRSMatrix crs;
  problem.Evaluate(ceres::Problem::EvaluateOptions(), nullptr, nullptr, nullptr, &crs);
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int r = 0; r < crs.num_rows; ++r) {
    for (int i = crs.rows[r]; i < crs.rows[r + 1]; ++i) J(r, crs.cols[i]) = crs.values[i];
  }
  const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(J).singularValues();
  return s.minCoeff() / s.maxCoeff();
}

struct Comparison {
  double worst_relative = 0.0;  // |C - C_ceres|_F / |C_ceres|_F over every update
  double min_singular_ratio = 1.0;
  int updates = 0;
};

// Feeds the flight's prism samples matched with the true local state and compares after every update
// from `compare_from_s` on.
Comparison run(const SyntheticFlight& flight, GlobalGraph& graph, double compare_from_s) {
  Comparison out;
  TimeNs next_update = kNsPerSecond / 5;
  for (const SensorEvent& e : flight.events()) {
    while (e.arrival_ns >= next_update) {
      graph.update();
      if (graph.initialized() && to_seconds(next_update) >= compare_from_s) {
        EXPECT_TRUE(graph.covariance_ok());
        const Matrix6 reference = ceres_dense_svd_covariance(graph);
        out.worst_relative =
            std::max(out.worst_relative, (graph.covariance() - reference).norm() / reference.norm());
        out.min_singular_ratio = std::min(out.min_singular_ratio, singular_value_ratio(graph.problem()));
        ++out.updates;
      }
      next_update += kNsPerSecond / 5;
    }
    if (e.kind != SensorEvent::Kind::kPrism) continue;
    graph.add(e.prism.t_ns, e.prism.p_BP, flight.X_OI(e.prism.t_ns) * flight.extrinsics().p_IP);
  }
  return out;
}

TEST(GlobalGraph, CovarianceEqualsCeresDenseSvdWhileMoving) {
  StreamParams streams;
  streams.duration_s = 30.0;
  const SyntheticFlight flight({}, {}, streams);
  GlobalGraph graph(GlobalGraphParams{});
  const Comparison c = run(flight, graph, 5.0);
  std::printf("moving: %d updates, covariance vs ceres DENSE_SVD worst relative %.2e (J singular ratio >= %.1e)\n",
              c.updates, c.worst_relative, c.min_singular_ratio);
  EXPECT_GT(c.updates, 100);
  EXPECT_GT(c.min_singular_ratio, 1e-7);  // full rank: an exact inverse
  EXPECT_LT(c.worst_relative, 1e-9);
}

TEST(GlobalGraph, CovarianceEqualsCeresDenseSvdStandingStillRankDeficient) {
  // Standing still with a guessed start and an uninformative prior, every prism sample at the same point
  // of O (no drift, no noise): the rotation of O about that point is unobserved and the Jacobian
  // rank-deficient, so both sides are pseudo-inverses.
  GlobalGraphParams params;
  params.initial_sigma_rotation = 1e9;
  GlobalGraph graph(params, false);
  const geometry::RigidTransform X_BO(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix(),
                                      Eigen::Vector3d(2.0, 1.0, 0.1));
  graph.set_initial_guess(X_BO);
  const Eigen::Vector3d p_OP(0.4, -0.2, 2.2);
  Comparison c;
  for (int k = 0; k < 25 * 15; ++k) {
    const TimeNs t = static_cast<TimeNs>(k) * kNsPerSecond / 15;
    graph.add(t, X_BO * p_OP, p_OP);
    if (k % 3 != 2) continue;
    graph.update();
    ASSERT_TRUE(graph.covariance_ok());
    const Matrix6 reference = ceres_dense_svd_covariance(graph);
    c.worst_relative = std::max(c.worst_relative, (graph.covariance() - reference).norm() / reference.norm());
    c.min_singular_ratio = std::min(c.min_singular_ratio, singular_value_ratio(graph.problem()));
    ++c.updates;
  }
  std::printf("standing still, rank-deficient: %d updates, covariance vs ceres DENSE_SVD worst relative %.2e "
              "(J singular ratio down to %.1e), yaw sigma %.3f deg\n",
              c.updates, c.worst_relative, c.min_singular_ratio, graph.sigma_yaw() * 180.0 / M_PI);
  EXPECT_GT(c.updates, 100);
  EXPECT_LT(c.min_singular_ratio, 1e-7);  // rank-deficient: a pseudo-inverse
  EXPECT_LT(c.worst_relative, 1e-9);
}

TEST(GlobalGraph, CovarianceStandingStillIllConditioned) {
  // The same with the drift of O: the rotation about the prism is barely observed (J's singular values
  // span 2.5e4, H's 6e8), full rank. The normal equations lose cond(H) eps against the SVD of J, so the
  // agreement is about 3e-8 here, not 1e-9; the sigma this reports is unaffected at any printed digit.
  TrajectoryParams trajectory;
  trajectory.stop_time = 0.0;
  StreamParams streams;
  streams.duration_s = 25.0;
  const SyntheticFlight flight(trajectory, {}, streams);
  GlobalGraphParams params;
  params.initial_sigma_rotation = 1e9;
  GlobalGraph graph(params, false);
  graph.set_initial_guess(flight.X_BO(0));
  const Comparison c = run(flight, graph, 1.0);
  std::printf("standing still, ill-conditioned: %d updates, covariance vs ceres DENSE_SVD worst relative %.2e "
              "(J singular ratio down to %.1e)\n", c.updates, c.worst_relative, c.min_singular_ratio);
  EXPECT_GT(c.updates, 100);
  EXPECT_LT(c.worst_relative, 1e-6);
}

TEST(GlobalGraph, DedicatedSolveEqualsCeresSolve) {
  // Two identical graphs fed the same 10 s of flight (with updates), then 0.6 s more without: one solved
  // by GlobalGraph::solve, the other by ceres::Solve on its problem(), both to convergence.
  StreamParams streams;
  streams.duration_s = 12.0;
  streams.prism_outlier_times = {9.5};
  const SyntheticFlight flight({}, {}, streams);
  GlobalGraph a(GlobalGraphParams{});
  GlobalGraph b(GlobalGraphParams{});
  TimeNs next_update = kNsPerSecond / 5;
  for (const SensorEvent& e : flight.events()) {
    if (e.arrival_ns > 10'600'000'000) break;
    while (e.arrival_ns >= next_update && next_update <= 10'000'000'000) {
      a.update();
      b.update();
      next_update += kNsPerSecond / 5;
    }
    if (e.kind != SensorEvent::Kind::kPrism) continue;
    const Eigen::Vector3d p_OP = flight.X_OI(e.prism.t_ns) * flight.extrinsics().p_IP;
    a.add(e.prism.t_ns, e.prism.p_BP, p_OP);
    b.add(e.prism.t_ns, e.prism.p_BP, p_OP);
  }
  ASSERT_TRUE(a.initialized());
  // Move the state off the optimum first so both have work to do.
  std::vector<double*> blocks_a;
  std::vector<double*> blocks_b;
  a.problem().GetParameterBlocks(&blocks_a);
  b.problem().GetParameterBlocks(&blocks_b);
  ASSERT_EQ(blocks_a.size(), blocks_b.size());
  for (std::size_t i = 0; i < blocks_a.size(); ++i) {
    blocks_a[i][6] += 0.01;
    blocks_b[i][6] += 0.01;
  }
  const SolveReport report = a.solve(100, 1e-16, 1e-14);
  ceres::Solver::Options options;
  options.max_num_iterations = 100;
  options.function_tolerance = 1e-16;
  options.gradient_tolerance = 1e-16;
  options.parameter_tolerance = 1e-16;
  options.linear_solver_type = ceres::DENSE_QR;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &b.problem(), &summary);
  double worst_rotation = 0.0;
  double worst_translation = 0.0;
  const std::vector<geometry::RigidTransform> wa = a.window();
  const std::vector<geometry::RigidTransform> wb = b.window();
  ASSERT_EQ(wa.size(), wb.size());
  for (std::size_t i = 0; i < wa.size(); ++i) {
    worst_rotation = std::max(worst_rotation, wa[i].quaternion().angularDistance(wb[i].quaternion()));
    worst_translation = std::max(worst_translation, (wa[i].translation() - wb[i].translation()).norm());
  }
  double cost_a = 0.0;
  double cost_b = 0.0;
  a.problem().Evaluate(ceres::Problem::EvaluateOptions(), &cost_a, nullptr, nullptr, nullptr);
  b.problem().Evaluate(ceres::Problem::EvaluateOptions(), &cost_b, nullptr, nullptr, nullptr);
  std::printf("cost dedicated %.12e ceres %.12e; %s\n", cost_a, cost_b, summary.BriefReport().c_str());
  std::printf("dedicated solve (%d iterations) vs ceres::Solve (%d): %zu nodes, worst %.2e rad, %.2e m\n",
              report.iterations, static_cast<int>(summary.iterations.size()) - 1, blocks_a.size(), worst_rotation,
              worst_translation);
  EXPECT_TRUE(report.converged);
  EXPECT_LT(worst_rotation, 1e-9);
  EXPECT_LT(worst_translation, 1e-9);
}

}  // namespace
}  // namespace plumbline::estimation
