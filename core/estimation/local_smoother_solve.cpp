// The local smoother's dedicated solve (LocalSolver::kBlockCholesky): Ceres's trust-region
// Levenberg-Marquardt (ceres/internal/trust_region_minimizer.cc, levenberg_marquardt_strategy.cc, 2.1)
// replayed step by step on the window, with the normal equations by 15 x 15 node blocks and
// block_cholesky.hpp in place of CHOLMOD. The residuals and Jacobians are the Problem's own cost
// functions, losses and manifold (the single definition of the model); what is Ceres's here is only the
// arithmetic around them. Test: tests/core/estimation/local_smoother_solve_test.cpp.

#include <algorithm>
#include <array>
#include <cassert>
#include <chrono>
#include <cmath>
#include <limits>
#include <type_traits>

#include <ceres/loss_function.h>

#include "core/estimation/local_smoother.hpp"
#include "core/estimation/local_smoother_nodes.hpp"
#include "core/estimation/marginalization.hpp"
#include "core/estimation/tangent_jacobians.hpp"

namespace plumbline::estimation {
namespace {

// Node vector layout: pose tangent [dphi, dp] at 0, velocity at 6, bias [b_a, b_g] at 9.
constexpr int kVelOffset = 6;
constexpr int kBiasOffset = 9;
constexpr int kNodeTangent = BlockCholesky::kBlock;

// Ceres's defaults (Solver::Options) that solver_options() leaves alone.
constexpr double kFunctionTolerance = 1e-6;
constexpr double kParameterTolerance = 1e-8;
constexpr double kGradientTolerance = 1e-10;
constexpr double kMinRelativeDecrease = 1e-3;
constexpr double kMaxTrustRegionRadius = 1e16;
constexpr double kMinTrustRegionRadius = 1e-32;
constexpr double kMinLmDiagonal = 1e-6;
constexpr double kMaxLmDiagonal = 1e32;
constexpr int kMaxConsecutiveInvalidSteps = 5;

}  // namespace

void LocalSmoother::analyze_window() {
  const int n = num_nodes();
  for (int k = 0; k < n; ++k) nodes_[k]->index = k;
  std::vector<BlockCholesky::Coupling> couplings;
  std::vector<char> separator(n, 0);
  for (int k = 0; k + 1 < n; ++k) couplings.push_back({k, k + 1});
  for (const MeasurementFactor& m : measurement_factors_) {
    separator[m.a->index] = 1;
    if (m.b == nullptr) continue;
    couplings.push_back({m.a->index, m.b->index, kPoseTangentSize, kPoseTangentSize});
    separator[m.b->index] = 1;
  }
  prior_layout_.clear();
  if (prior_factor_ != nullptr) {
    for (const double* block : prior_factor_->blocks()) {
      PriorBlock pb{-1, 0, 0, 0};
      for (int k = 0; k < n && pb.node < 0; ++k) {
        const Node& node = *nodes_[k];
        if (block == node.pose) pb = {k, 0, kPoseTangentSize, kPoseSize};
        if (block == node.vel) pb = {k, kVelOffset, kVelocitySize, kVelocitySize};
        if (block == node.bias) pb = {k, kBiasOffset, kBiasSize, kBiasSize};
      }
      assert(pb.node >= 0);
      prior_layout_.push_back(pb);
      separator[pb.node] = 1;
    }
    for (std::size_t a = 0; a < prior_layout_.size(); ++a) {
      for (std::size_t b = a + 1; b < prior_layout_.size(); ++b) {
        const PriorBlock& pa = prior_layout_[a];
        const PriorBlock& pb = prior_layout_[b];
        if (pa.node != pb.node) couplings.push_back({pa.node, pb.node, pa.offset + pa.tangent, pb.offset + pb.tangent});
      }
    }
  }
  // The nodes only the IMU chain touches first (each run of them condenses into one link of the two
  // measurement nodes around it), then the rest; both in time order.
  std::vector<int> order;
  order.reserve(n);
  for (int k = 0; k < n; ++k) {
    if (separator[k] == 0) order.push_back(k);
  }
  for (int k = 0; k < n; ++k) {
    if (separator[k] != 0) order.push_back(k);
  }
  normal_.analyze(n, couplings, order);
}

double LocalSmoother::evaluate(bool with_jacobians, double* gradient_max_norm) {
  const int n = num_nodes();
  if (with_jacobians) {
    normal_.set_zero();
    gradient_.assign(n, NodeVector::Zero());
    plus_jacobians_.resize(n);
    for (int k = 0; k < n; ++k) pose_manifold_.PlusJacobian(nodes_[k]->pose, plus_jacobians_[k].data());
  }
  double cost = 0.0;
  // IMU and bias random-walk factors of the chain.
  for (int k = 0; k + 1 < n; ++k) {
    Node& a = *nodes_[k];
    Node& b = *nodes_[k + 1];
    const Link& link = *a.next;
    assert(link.to == &b);
    {
      // The IMU factor's tangent Jacobian (its Evaluate's ambient ones times PlusJacobian), transposed on
      // [node k | pose and velocity of node k + 1] (24 x 9), so J^T J is a product of whole packets (Eigen's
      // general product on these shapes spent most of its time packing).
      const double* params[5] = {a.pose, a.vel, a.bias, b.pose, b.vel};
      Eigen::Matrix<double, 9, 1> r;
      ImuFactor::TangentJacobian Jt;
      link.factor->evaluate_tangent(params, r.data(), with_jacobians ? &Jt : nullptr);
      cost += 0.5 * r.squaredNorm();
      if (with_jacobians) {
        Eigen::Matrix<double, 24, 24> H;
        H.noalias() = Jt.lazyProduct(Jt.transpose());
        const Eigen::Matrix<double, 24, 1> g = Jt.lazyProduct(r);
        normal_.diagonal(k) += H.topLeftCorner<kNodeTangent, kNodeTangent>();
        normal_.diagonal(k + 1).topLeftCorner<9, 9>() += H.bottomRightCorner<9, 9>();
        normal_.add_coupling(k, k + 1, H.topRightCorner<kNodeTangent, 9>());
        gradient_[k] += g.head<kNodeTangent>();
        gradient_[k + 1].head<9>() += g.tail<9>();
      }
    }
    {
      const double* params[2] = {a.bias, b.bias};
      Vector6 r;
      Eigen::Matrix<double, 6, 6, Eigen::RowMajor> Ji;
      Eigen::Matrix<double, 6, 6, Eigen::RowMajor> Jj;
      double* jac[2] = {Ji.data(), Jj.data()};
      link.bias_factor->Evaluate(params, r.data(), with_jacobians ? jac : nullptr);
      cost += 0.5 * r.squaredNorm();
      if (with_jacobians) {
        normal_.diagonal(k).bottomRightCorner<6, 6>().noalias() += Ji.transpose() * Ji;
        normal_.diagonal(k + 1).bottomRightCorner<6, 6>().noalias() += Jj.transpose() * Jj;
        normal_.add_coupling(k, k + 1, (Ji.transpose() * Jj).eval(), kBiasOffset, kBiasOffset);
        gradient_[k].tail<6>().noalias() += Ji.transpose() * r;
        gradient_[k + 1].tail<6>().noalias() += Jj.transpose() * r;
      }
    }
  }
  // VIO and prism factors on one pose (VIO absolute) or two (VIO between, prism), with their robust losses.
  auto measurement = [&]<int Rows, int Poses>(const MeasurementFactor& m, std::integral_constant<int, Rows>,
                                               std::integral_constant<int, Poses>) {
    const Node* on[2] = {m.a, m.b};
    const double* params[2] = {m.a->pose, Poses == 2 ? m.b->pose : nullptr};
    Eigen::Matrix<double, Rows, 1> r;
    std::array<Eigen::Matrix<double, Rows, 7, Eigen::RowMajor>, Poses> Ja;
    double* jac[Poses];
    for (int p = 0; p < Poses; ++p) jac[p] = Ja[p].data();
    m.cost->Evaluate(params, r.data(), with_jacobians ? jac : nullptr);
    const double sq = r.squaredNorm();
    double rho[3];
    m.loss->Evaluate(sq, rho);
    cost += 0.5 * rho[0];
    if (!with_jacobians) return;
    constexpr int kCols = 6 * Poses;
    Eigen::Matrix<double, Rows, kCols> J;
    for (int p = 0; p < Poses; ++p) {
      J.template middleCols<6>(6 * p) = to_tangent<Rows>(Ja[p].data(), plus_jacobians_[on[p]->index]);
    }
    correct_for_loss<Rows, kCols>(rho, sq, r, J);
    const Eigen::Matrix<double, kCols, Rows> Jt = J.transpose();
    Eigen::Matrix<double, kCols, kCols> H;
    H.noalias() = Jt.lazyProduct(Jt.transpose());
    const Eigen::Matrix<double, kCols, 1> g = Jt.lazyProduct(r);
    for (int p = 0; p < Poses; ++p) {
      normal_.diagonal(on[p]->index).template topLeftCorner<6, 6>() += H.template block<6, 6>(6 * p, 6 * p);
      gradient_[on[p]->index].template head<6>() += g.template segment<6>(6 * p);
    }
    if constexpr (Poses == 2) normal_.add_coupling(m.a->index, m.b->index, H.template topRightCorner<6, 6>());
  };
  for (const MeasurementFactor& m : measurement_factors_) {
    if (m.b == nullptr) {
      assert(m.cost->num_residuals() == 4);
      measurement(m, std::integral_constant<int, 4>{}, std::integral_constant<int, 1>{});
    } else if (m.cost->num_residuals() == 6) {
      measurement(m, std::integral_constant<int, 6>{}, std::integral_constant<int, 2>{});
    } else {
      assert(m.cost->num_residuals() == 3);
      measurement(m, std::integral_constant<int, 3>{}, std::integral_constant<int, 2>{});
    }
  }
  // The prior of what left the window.
  if (prior_factor_ != nullptr) {
    const int rows = prior_factor_->num_residuals();
    const std::size_t nb = prior_layout_.size();
    std::vector<const double*> params(nb);
    std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> Ja(nb);
    std::vector<double*> jac(nb);
    for (std::size_t b = 0; b < nb; ++b) {
      params[b] = prior_factor_->blocks()[b];
      Ja[b].resize(rows, prior_layout_[b].ambient);
      jac[b] = Ja[b].data();
    }
    Eigen::VectorXd r(rows);
    prior_factor_->Evaluate(params.data(), r.data(), with_jacobians ? jac.data() : nullptr);
    cost += 0.5 * r.squaredNorm();
    if (with_jacobians) {
      std::vector<Eigen::MatrixXd> J(nb);
      for (std::size_t b = 0; b < nb; ++b) {
        const PriorBlock& pb = prior_layout_[b];
        if (pb.ambient == kPoseSize) {
          J[b].resize(rows, 6);
          J[b].leftCols<3>().noalias() = Ja[b].leftCols<4>() * plus_jacobians_[pb.node].topLeftCorner<4, 3>();
          J[b].rightCols<3>() = Ja[b].rightCols<3>();
        } else {
          J[b] = Ja[b];
        }
        gradient_[pb.node].segment(pb.offset, pb.tangent).noalias() += J[b].transpose() * r;
      }
      for (std::size_t u = 0; u < nb; ++u) {
        for (std::size_t v = 0; v < nb; ++v) {
          const PriorBlock& pu = prior_layout_[u];
          const PriorBlock& pv = prior_layout_[v];
          if (pu.node == pv.node) {
            normal_.diagonal(pu.node).block(pu.offset, pv.offset, pu.tangent, pv.tangent).noalias() +=
                J[u].transpose() * J[v];
          } else if (pu.node < pv.node) {
            normal_.add_coupling(pu.node, pv.node, (J[u].transpose() * J[v]).eval(), pu.offset, pv.offset);
          }
        }
      }
    }
  }
  if (with_jacobians && gradient_max_norm != nullptr) {
    // Ceres's |x - Plus(x, -g)|_inf, in the ambient space.
    double norm = 0.0;
    for (int k = 0; k < n; ++k) {
      const Node& node = *nodes_[k];
      const Vector6 minus_g = -gradient_[k].head<6>();
      double moved[kPoseSize];
      pose_manifold_.Plus(node.pose, minus_g.data(), moved);
      for (int i = 0; i < kPoseSize; ++i) norm = std::max(norm, std::abs(node.pose[i] - moved[i]));
      norm = std::max(norm, gradient_[k].tail<9>().cwiseAbs().maxCoeff());
    }
    *gradient_max_norm = norm;
  }
  return cost;
}

SolveReport LocalSmoother::solve_block_cholesky(int max_iterations) {
  const auto start = std::chrono::steady_clock::now();
  SolveReport report;
  const int n = num_nodes();
  constexpr int kNodeAmbient = kPoseSize + kVelocitySize + kBiasSize;
  auto save_state = [&] {
    saved_state_.resize(static_cast<std::size_t>(n) * kNodeAmbient);
    for (int k = 0; k < n; ++k) {
      const Node& node = *nodes_[k];
      double* out = saved_state_.data() + static_cast<std::size_t>(k) * kNodeAmbient;
      std::copy(node.pose, node.pose + kPoseSize, out);
      std::copy(node.vel, node.vel + kVelocitySize, out + kPoseSize);
      std::copy(node.bias, node.bias + kBiasSize, out + kPoseSize + kVelocitySize);
    }
  };
  auto restore_state = [&] {
    for (int k = 0; k < n; ++k) {
      Node& node = *nodes_[k];
      const double* in = saved_state_.data() + static_cast<std::size_t>(k) * kNodeAmbient;
      std::copy(in, in + kPoseSize, node.pose);
      std::copy(in + kPoseSize, in + kPoseSize + kVelocitySize, node.vel);
      std::copy(in + kPoseSize + kVelocitySize, in + kNodeAmbient, node.bias);
    }
  };
  auto state_norm = [&] {
    double sum = 0.0;
    for (int k = 0; k < n; ++k) {
      const Node& node = *nodes_[k];
      for (double v : node.pose) sum += v * v;
      for (double v : node.vel) sum += v * v;
      for (double v : node.bias) sum += v * v;
    }
    return std::sqrt(sum);
  };
  auto finish = [&](bool converged) {
    report.converged = converged;
    report.solver_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return report;
  };

  analyze_window();
  // Iteration zero: cost, Jacobian, gradient; the Jacobi scaling from this Jacobian's column norms.
  double gradient_max_norm = 0.0;
  double cost = evaluate(true, &gradient_max_norm);
  scaling_.resize(n);
  for (int k = 0; k < n; ++k) {
    scaling_[k] = (normal_.diagonal(k).diagonal().cwiseSqrt().array() + 1.0).inverse().matrix();
    gradient_[k] = gradient_[k].cwiseProduct(scaling_[k]);
  }
  normal_.scale(scaling_);
  if (gradient_max_norm <= kGradientTolerance) return finish(true);

  double radius = params_.initial_trust_region_radius;
  double decrease_factor = 2.0;
  bool reuse_diagonal = false;
  double x_norm = -1.0;  // as Ceres: unset until the first successful step
  int invalid_steps = 0;
  lm_diagonal_.resize(n);
  damping_.resize(n);
  step_.resize(n);
  for (int iteration = 1;; ++iteration) {
    if (iteration > max_iterations) return finish(false);
    // The LM step in the scaled space: (J'^T J' + diag(J'^T J') / radius) y = -J'^T r, delta = S y.
    if (!reuse_diagonal) {
      for (int k = 0; k < n; ++k) {
        lm_diagonal_[k] = normal_.diagonal(k).diagonal().cwiseMax(kMinLmDiagonal).cwiseMin(kMaxLmDiagonal);
      }
    }
    for (int k = 0; k < n; ++k) damping_[k] = lm_diagonal_[k] / radius;
    bool valid = normal_.factorize(damping_);
    double model_cost_change = 0.0;
    if (valid) {
      for (int k = 0; k < n; ++k) step_[k] = -gradient_[k];
      normal_.solve(step_);
      // -(J' y)^T (r + J' y / 2) = -(y^T g' + y^T H' y / 2)
      normal_.multiply(step_, model_);
      for (int k = 0; k < n; ++k) model_cost_change -= step_[k].dot(gradient_[k] + 0.5 * model_[k]);
      valid = model_cost_change > 0.0;
    }
    if (!valid) {
      if (++invalid_steps >= kMaxConsecutiveInvalidSteps) return finish(false);
      radius /= decrease_factor;
      decrease_factor *= 2.0;
      reuse_diagonal = true;
      ++report.iterations;
      if (iteration >= max_iterations) return finish(false);
      if (radius <= kMinTrustRegionRadius) return finish(true);
      continue;
    }
    invalid_steps = 0;
    // Candidate x + delta through the manifold; the step norm in the ambient space.
    save_state();
    double step_norm2 = 0.0;
    for (int k = 0; k < n; ++k) {
      Node& node = *nodes_[k];
      const NodeVector delta = step_[k].cwiseProduct(scaling_[k]);
      double moved[kPoseSize];
      pose_manifold_.Plus(node.pose, delta.data(), moved);
      for (int i = 0; i < kPoseSize; ++i) {
        step_norm2 += (moved[i] - node.pose[i]) * (moved[i] - node.pose[i]);
        node.pose[i] = moved[i];
      }
      for (int i = 0; i < kVelocitySize; ++i) {
        const double v = node.vel[i] + delta[kVelOffset + i];
        step_norm2 += (v - node.vel[i]) * (v - node.vel[i]);
        node.vel[i] = v;
      }
      for (int i = 0; i < kBiasSize; ++i) {
        const double v = node.bias[i] + delta[kBiasOffset + i];
        step_norm2 += (v - node.bias[i]) * (v - node.bias[i]);
        node.bias[i] = v;
      }
    }
    const double candidate_cost = evaluate(false, nullptr);
    // Ceres's tolerances end the solve at the point before the candidate.
    if (std::sqrt(step_norm2) <= kParameterTolerance * (x_norm + kParameterTolerance) ||
        std::abs(cost - candidate_cost) <= kFunctionTolerance * cost) {
      restore_state();
      return finish(true);
    }
    const double relative_decrease = (cost - candidate_cost) / model_cost_change;
    ++report.iterations;
    if (relative_decrease > kMinRelativeDecrease) {
      cost = candidate_cost;
      x_norm = state_norm();
      radius = std::min(kMaxTrustRegionRadius,
                        radius / std::max(1.0 / 3.0, 1.0 - std::pow(2.0 * relative_decrease - 1.0, 3)));
      decrease_factor = 2.0;
      reuse_diagonal = false;
      // Ceres evaluates the Jacobian at the new point before its iteration limit check; the limit comes
      // first, so the last one is skipped.
      if (iteration >= max_iterations) return finish(false);
      cost = evaluate(true, &gradient_max_norm);
      for (int k = 0; k < n; ++k) gradient_[k] = gradient_[k].cwiseProduct(scaling_[k]);
      normal_.scale(scaling_);
      if (gradient_max_norm <= kGradientTolerance) return finish(true);
    } else {
      restore_state();
      radius /= decrease_factor;
      decrease_factor *= 2.0;
      reuse_diagonal = true;
      if (iteration >= max_iterations) return finish(false);
      if (radius <= kMinTrustRegionRadius) return finish(true);
    }
  }
}

}  // namespace plumbline::estimation
