#include "core/estimation/global_graph.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <ceres/covariance.h>
#include <ceres/loss_function.h>
#include <ceres/solver.h>

#include "core/estimation/global_factors.hpp"
#include "core/estimation/marginalization.hpp"
#include "core/estimation/state_blocks.hpp"
#include "core/geometry/so3.hpp"

namespace plumbline::estimation {

struct GlobalGraph::Node {
  TimeNs t_ns = 0;
  double pose[kPoseSize] = {0, 0, 0, 1, 0, 0, 0};
  ceres::ResidualBlockId between_id = nullptr;  // to the next node
  std::vector<ceres::ResidualBlockId> references;
};

std::optional<geometry::RigidTransform> align_yaw_translation(const std::vector<Eigen::Vector3d>& p_O,
                                                             const std::vector<Eigen::Vector3d>& p_B) {
  assert(p_O.size() == p_B.size());
  if (p_O.size() < 2) return std::nullopt;
  Eigen::Vector3d c_O = Eigen::Vector3d::Zero();
  Eigen::Vector3d c_B = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < p_O.size(); ++i) {
    c_O += p_O[i];
    c_B += p_B[i];
  }
  c_O /= static_cast<double>(p_O.size());
  c_B /= static_cast<double>(p_B.size());
  double s = 0.0;
  double c = 0.0;
  for (std::size_t i = 0; i < p_O.size(); ++i) {
    const Eigen::Vector3d o = p_O[i] - c_O;
    const Eigen::Vector3d b = p_B[i] - c_B;
    s += o.x() * b.y() - o.y() * b.x();
    c += o.x() * b.x() + o.y() * b.y();
  }
  if (std::hypot(s, c) < 1e-12) return std::nullopt;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(std::atan2(s, c), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return geometry::RigidTransform(R, c_B - R * c_O);
}

GlobalGraph::GlobalGraph(const GlobalGraphParams& params, bool closed_form_init)
    : params_(params),
      closed_form_init_(closed_form_init),
      loss_(new ceres::CauchyLoss(params.reference_cauchy_sigmas), ceres::TAKE_OWNERSHIP) {
  ceres::Problem::Options options;
  options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  options.enable_fast_removal = true;
  options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  problem_ = std::make_unique<ceres::Problem>(options);
}

GlobalGraph::~GlobalGraph() = default;

void GlobalGraph::initialize(const geometry::RigidTransform& X_BO, TimeNs t) {
  auto node = std::make_unique<Node>();
  node->t_ns = t;
  pose_to_block(X_BO, node->pose);
  problem_->AddParameterBlock(node->pose, kPoseSize, &pose_manifold_);
  Eigen::Matrix<double, 6, 1> inv_sigma;
  inv_sigma << Eigen::Vector3d::Constant(1.0 / params_.initial_sigma_rotation),
      Eigen::Vector3d::Constant(1.0 / params_.initial_sigma_translation);
  Eigen::MatrixXd L = inv_sigma.asDiagonal();
  auto prior = LinearPrior::from_sqrt_information({node->pose}, {kPoseSize}, {kPoseTangentSize}, L);
  prior_id_ = problem_->AddResidualBlock(prior.release(), nullptr, node->pose);
  nodes_.push_back(std::move(node));
  since_node_ = 0;
}

void GlobalGraph::add_node(TimeNs t) {
  Node* last = nodes_.back().get();
  auto node = std::make_unique<Node>();
  node->t_ns = t;
  std::copy(last->pose, last->pose + kPoseSize, node->pose);
  problem_->AddParameterBlock(node->pose, kPoseSize, &pose_manifold_);
  const double dt = std::max(to_seconds(t - last->t_ns), 1e-3);
  last->between_id = problem_->AddResidualBlock(
      new IdentityBetweenFactor(params_.drift_sigma_rotation * std::sqrt(dt), params_.drift_sigma_translation * std::sqrt(dt)),
      nullptr, last->pose, node->pose);
  nodes_.push_back(std::move(node));
  since_node_ = 0;
}

void GlobalGraph::add_factor(const Measurement& m) {
  if (since_node_ >= params_.prism_per_node) add_node(m.t);
  Node* n = nodes_.back().get();
  n->references.push_back(problem_->AddResidualBlock(new ReferenceFrameFactor(m.p_BP, m.p_OP, params_.reference_sigma),
                                                     &loss_, n->pose));
  ++since_node_;
}

void GlobalGraph::add(TimeNs t, const Eigen::Vector3d& p_BP, const Eigen::Vector3d& p_OP) {
  const Measurement m{t, p_BP, p_OP};
  if (initialized()) {
    add_factor(m);
    return;
  }
  if (!closed_form_init_) {
    initialize(guess_.value_or(geometry::RigidTransform()), t);
    add_factor(m);
    return;
  }
  init_buffer_.push_back(m);
  if (static_cast<int>(init_buffer_.size()) < params_.init_min_measurements) return;
  Eigen::Vector2d lo = init_buffer_.front().p_OP.head<2>();
  Eigen::Vector2d hi = lo;
  std::vector<Eigen::Vector3d> p_O;
  std::vector<Eigen::Vector3d> p_B;
  for (const Measurement& b : init_buffer_) {
    lo = lo.cwiseMin(b.p_OP.head<2>());
    hi = hi.cwiseMax(b.p_OP.head<2>());
    p_O.push_back(b.p_OP);
    p_B.push_back(b.p_BP);
  }
  if ((hi - lo).norm() < params_.init_min_extent) {
    // Not enough motion yet: keep the newest measurements only (bounded buffer).
    if (init_buffer_.size() > 4 * static_cast<std::size_t>(params_.init_min_measurements)) {
      init_buffer_.erase(init_buffer_.begin());
    }
    return;
  }
  const auto X_BO = align_yaw_translation(p_O, p_B);
  if (!X_BO) return;
  initialize(*X_BO, init_buffer_.front().t);
  for (const Measurement& b : init_buffer_) add_factor(b);
  init_buffer_.clear();
}

geometry::RigidTransform GlobalGraph::X_BO() const {
  assert(initialized());
  return pose_from_block(nodes_.back()->pose);
}

SolveReport GlobalGraph::update() {
  SolveReport report;
  if (!initialized()) return report;
  ceres::Solver::Options o;
  o.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  o.max_num_iterations = params_.max_iterations;
  o.num_threads = 1;
  o.logging_type = ceres::SILENT;
  constexpr double kConvergedRms = 3.0;
  constexpr double kWideSigmas = 100.0;
  const double scale = rms_whitened_ > kConvergedRms ? kWideSigmas : params_.reference_cauchy_sigmas;
  loss_.Reset(new ceres::CauchyLoss(scale), ceres::TAKE_OWNERSHIP);
  ceres::Solver::Summary summary;
  ceres::Solve(o, problem_.get(), &summary);
  {
    // RMS of the whitened reference residuals without the loss: the convergence test of the next update.
    double sum2 = 0.0;
    int n = 0;
    for (const auto& node : nodes_) {
      for (ceres::ResidualBlockId id : node->references) {
        double r[3];
        double cost = 0.0;
        problem_->EvaluateResidualBlock(id, false, &cost, r, nullptr);
        sum2 += r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        n += 3;
      }
    }
    rms_whitened_ = n > 0 ? std::sqrt(sum2 / n) : 0.0;
  }
  report.iterations = static_cast<int>(summary.iterations.size()) - 1;
  report.solver_time_s = summary.total_time_in_seconds;
  report.converged = summary.termination_type == ceres::CONVERGENCE;
  const int before = num_nodes();
  marginalize_old();
  report.marginalized = before - num_nodes();
  report.nodes = num_nodes();
  compute_covariance();
  return report;
}

void GlobalGraph::marginalize_old() {
  const TimeNs horizon = nodes_.back()->t_ns - params_.window_ns;
  std::size_t count = 0;
  while (count + 2 < nodes_.size() && nodes_[count]->t_ns < horizon) ++count;
  if (count == 0) return;
  std::vector<double*> removed;
  std::vector<ceres::ResidualBlockId> factors;
  if (prior_id_ != nullptr) factors.push_back(prior_id_);
  for (std::size_t i = 0; i < count; ++i) {
    removed.push_back(nodes_[i]->pose);
    factors.insert(factors.end(), nodes_[i]->references.begin(), nodes_[i]->references.end());
    if (nodes_[i]->between_id != nullptr) factors.push_back(nodes_[i]->between_id);
  }
  std::unique_ptr<LinearPrior> prior = marginalize(*problem_, factors, removed);
  for (ceres::ResidualBlockId id : factors) problem_->RemoveResidualBlock(id);
  prior_id_ = nullptr;
  for (double* b : removed) problem_->RemoveParameterBlock(b);
  nodes_.erase(nodes_.begin(), nodes_.begin() + static_cast<long>(count));
  if (prior) {
    std::vector<double*> blocks = prior->blocks();
    prior_id_ = problem_->AddResidualBlock(prior.release(), nullptr, blocks);
  }
}

void GlobalGraph::compute_covariance() {
  // Sparse QR first: the window is a chain, so it is fast, and exact while the Jacobian has full rank
  // (the robot has moved). Standing still the yaw is unobservable and the Jacobian rank-deficient:
  // sparse QR refuses it, and the dense SVD's pseudo-inverse drops the directions the data does not
  // observe (about ten times slower on a full window: it was most of a global update).
  double* newest = nodes_.back()->pose;
  const std::vector<std::pair<const double*, const double*>> blocks = {{newest, newest}};
  for (const ceres::CovarianceAlgorithmType algorithm : {ceres::SPARSE_QR, ceres::DENSE_SVD}) {
    ceres::Covariance::Options options;
    options.algorithm_type = algorithm;
    options.null_space_rank = -1;  // DENSE_SVD: pseudo-inverse
    options.num_threads = 1;
    ceres::Covariance covariance(options);
    if (!covariance.Compute(blocks, problem_.get())) continue;
    Eigen::Matrix<double, 6, 6, Eigen::RowMajor> C;
    covariance.GetCovarianceBlockInTangentSpace(newest, newest, C.data());
    covariance_ = C;
    covariance_ok_ = true;
    return;
  }
  covariance_ok_ = false;
}

double GlobalGraph::sigma_yaw() const {
  if (!initialized()) return M_PI;
  const Eigen::Vector3d z_O = X_BO().rotation().transpose() * Eigen::Vector3d::UnitZ();
  return std::sqrt(std::max(0.0, z_O.dot(covariance_.topLeftCorner<3, 3>() * z_O)));
}

double GlobalGraph::sigma_horizontal(const Eigen::Vector3d& p_O) const {
  if (!initialized()) return 1e3;
  const Eigen::Matrix3d R = X_BO().rotation();
  Eigen::Matrix<double, 3, 6> J;
  J << -R * geometry::hat(p_O), Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d S = J * covariance_ * J.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(S.topLeftCorner<2, 2>());
  return std::sqrt(std::max(0.0, es.eigenvalues().maxCoeff()));
}

}  // namespace plumbline::estimation
