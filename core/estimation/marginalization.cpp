#include "core/estimation/marginalization.hpp"

#include <algorithm>
#include <cassert>
#include <unordered_map>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "core/geometry/so3.hpp"

namespace plumbline::estimation {
namespace {

bool is_pose(int ambient, int tangent) { return ambient == 7 && tangent == 6; }

// x [-] x0 in the tangent of the block, and d(x [-] x0)/d(tangent at x).
void block_minus(const double* x, const Eigen::VectorXd& x0, int tangent, Eigen::Ref<Eigen::VectorXd> d,
                 Eigen::Ref<Eigen::MatrixXd> D) {
  D.setIdentity();
  if (is_pose(static_cast<int>(x0.size()), tangent)) {
    const Eigen::Quaterniond q(Eigen::Map<const Eigen::Quaterniond>(x).normalized());
    const Eigen::Quaterniond q0(Eigen::Map<const Eigen::Quaterniond>(x0.data()).normalized());
    const Eigen::Vector3d dphi = geometry::log_quaternion(q0.conjugate() * q);
    d.head<3>() = dphi;
    for (int i = 0; i < 3; ++i) d[3 + i] = x[4 + i] - x0[4 + i];
    D.topLeftCorner<3, 3>() = geometry::right_jacobian_inverse_so3(dphi);
  } else {
    for (int i = 0; i < tangent; ++i) d[i] = x[i] - x0[i];
  }
}

}  // namespace

LinearPrior::LinearPrior(std::vector<double*> blocks, std::vector<int> tangent_sizes,
                         std::vector<Eigen::VectorXd> x0, Eigen::MatrixXd J, Eigen::VectorXd e)
    : blocks_(std::move(blocks)),
      tangent_sizes_(std::move(tangent_sizes)),
      x0_(std::move(x0)),
      J_(std::move(J)),
      e_(std::move(e)) {
  assert(blocks_.size() == tangent_sizes_.size() && blocks_.size() == x0_.size());
  set_num_residuals(static_cast<int>(J_.rows()));
  for (const Eigen::VectorXd& x : x0_) mutable_parameter_block_sizes()->push_back(static_cast<int>(x.size()));
}

std::unique_ptr<LinearPrior> LinearPrior::from_sqrt_information(std::vector<double*> blocks,
                                                                std::vector<int> ambient_sizes,
                                                                std::vector<int> tangent_sizes,
                                                                Eigen::MatrixXd sqrt_information) {
  std::vector<Eigen::VectorXd> x0;
  for (std::size_t i = 0; i < blocks.size(); ++i) {
    x0.emplace_back(Eigen::Map<const Eigen::VectorXd>(blocks[i], ambient_sizes[i]));
  }
  Eigen::VectorXd e = Eigen::VectorXd::Zero(sqrt_information.rows());
  return std::make_unique<LinearPrior>(std::move(blocks), std::move(tangent_sizes), std::move(x0),
                                       std::move(sqrt_information), std::move(e));
}

bool LinearPrior::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  const int rows = static_cast<int>(J_.rows());
  Eigen::Map<Eigen::VectorXd> r(residuals, rows);
  r = e_;
  int col = 0;
  for (std::size_t b = 0; b < x0_.size(); ++b) {
    const int t = tangent_sizes_[b];
    const int ambient = static_cast<int>(x0_[b].size());
    Eigen::VectorXd d(t);
    Eigen::MatrixXd D(t, t);
    block_minus(parameters[b], x0_[b], t, d, D);
    r.noalias() += J_.middleCols(col, t) * d;
    if (jacobians != nullptr && jacobians[b] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> Ja(jacobians[b], rows,
                                                                                           ambient);
      const Eigen::MatrixXd Jt = J_.middleCols(col, t) * D;
      if (is_pose(ambient, t)) {
        // Tangent to ambient through the manifold's MinusJacobian (state_blocks.hpp).
        const Eigen::Map<const Eigen::Quaterniond> q(parameters[b]);
        Eigen::Matrix<double, 3, 4> Mq;
        Mq.leftCols<3>() = 2.0 * (q.w() * Eigen::Matrix3d::Identity() - geometry::hat(q.vec()));
        Mq.col(3) = -2.0 * q.vec();
        Ja.leftCols<4>() = Jt.leftCols<3>() * Mq;
        Ja.rightCols<3>() = Jt.rightCols<3>();
      } else {
        Ja = Jt;
      }
    }
    col += t;
  }
  return true;
}

std::unique_ptr<LinearPrior> marginalize(const ceres::Problem& problem,
                                         const std::vector<ceres::ResidualBlockId>& factors,
                                         const std::vector<double*>& removed) {
  // Column layout: removed blocks first, then kept blocks in order of first appearance (deterministic
  // for a deterministic factor order).
  std::vector<double*> order(removed.begin(), removed.end());
  std::unordered_map<const double*, int> index;
  for (std::size_t i = 0; i < order.size(); ++i) index[order[i]] = static_cast<int>(i);
  std::vector<std::vector<double*>> factor_blocks(factors.size());
  for (std::size_t f = 0; f < factors.size(); ++f) {
    problem.GetParameterBlocksForResidualBlock(factors[f], &factor_blocks[f]);
    for (double* b : factor_blocks[f]) {
      if (index.count(b) == 0) {
        index[b] = static_cast<int>(order.size());
        order.push_back(b);
      }
    }
  }
  std::vector<int> offset(order.size() + 1, 0);
  for (std::size_t i = 0; i < order.size(); ++i) {
    const int t = problem.IsParameterBlockConstant(order[i]) ? 0 : problem.ParameterBlockTangentSize(order[i]);
    offset[i + 1] = offset[i] + t;
  }
  const int n = offset.back();
  const int nm = offset[removed.size()];
  if (n == nm) return nullptr;

  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
  // Per factor, its blocks' Jacobians side by side (J_f, m x the sum of their tangents), so J_f^T J_f and
  // J_f^T r are one product each, scattered into H and g by block.
  std::vector<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>> J;
  std::vector<double*> jac;
  std::vector<int> column;  // the block's first column in J_f, -1 if constant
  Eigen::MatrixXd Jf;
  Eigen::MatrixXd Hf;
  Eigen::VectorXd gf;
  Eigen::VectorXd r;
  for (std::size_t f = 0; f < factors.size(); ++f) {
    const ceres::CostFunction* cost = problem.GetCostFunctionForResidualBlock(factors[f]);
    const int m = cost->num_residuals();
    const std::vector<double*>& blocks = factor_blocks[f];
    J.resize(blocks.size());
    jac.assign(blocks.size(), nullptr);
    column.assign(blocks.size(), -1);
    int cols = 0;
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      const int i = index[blocks[b]];
      const int t = offset[i + 1] - offset[i];
      if (t == 0) continue;
      J[b].resize(m, t);
      jac[b] = J[b].data();
      column[b] = cols;
      cols += t;
    }
    r.resize(m);
    double c = 0.0;
    problem.EvaluateResidualBlock(factors[f], true, &c, r.data(), jac.data());
    Jf.resize(m, cols);
    for (std::size_t b = 0; b < blocks.size(); ++b) {
      if (jac[b] != nullptr) Jf.middleCols(column[b], J[b].cols()) = J[b];
    }
    Hf.resize(cols, cols);
    Hf.noalias() = Jf.transpose() * Jf;
    gf.resize(cols);
    gf.noalias() = Jf.transpose() * r;
    for (std::size_t a = 0; a < blocks.size(); ++a) {
      if (jac[a] == nullptr) continue;
      const int ia = offset[index[blocks[a]]];
      const int ta = static_cast<int>(J[a].cols());
      g.segment(ia, ta) += gf.segment(column[a], ta);
      for (std::size_t b = 0; b < blocks.size(); ++b) {
        if (jac[b] == nullptr) continue;
        const int ib = offset[index[blocks[b]]];
        const int tb = static_cast<int>(J[b].cols());
        H.block(ia, ib, ta, tb) += Hf.block(column[a], column[b], ta, tb);
      }
    }
  }

  // Schur complement. H_mm is nearly always clearly definite (IMU and bias factors tie every removed
  // block): a Cholesky solve of [H_mk, g_m] then, a tenth of the eigen-decomposition's cost; otherwise
  // (never seen in flight) the pseudo-inverse by eigen-decomposition, dropping eigenvalues below 1e-14
  // of the largest. Both give the same complement to rounding where both apply.
  const int nk = n - nm;
  const Eigen::MatrixXd Hkm = H.bottomLeftCorner(nk, nm);
  Eigen::MatrixXd rhs(nm, nk + 1);
  rhs.leftCols(nk) = Hkm.transpose();
  rhs.col(nk) = g.head(nm);
  Eigen::MatrixXd X;  // H_mm^-1 [H_mk, g_m]
  const Eigen::LLT<Eigen::MatrixXd> llt_m(H.topLeftCorner(nm, nm));
  const Eigen::VectorXd pivots = llt_m.matrixLLT().diagonal().cwiseAbs2();
  if (llt_m.info() == Eigen::Success && pivots.minCoeff() > 1e-10 * pivots.maxCoeff()) {
    X = llt_m.solve(rhs);
  } else {
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es_m(H.topLeftCorner(nm, nm));
    const Eigen::VectorXd lm = es_m.eigenvalues();
    const double tol_m = std::max(1e-300, lm.cwiseAbs().maxCoeff() * 1e-14);
    const Eigen::VectorXd lm_inv = lm.unaryExpr([tol_m](double l) { return l > tol_m ? 1.0 / l : 0.0; });
    X = es_m.eigenvectors() * (lm_inv.asDiagonal() * (es_m.eigenvectors().transpose() * rhs));
  }
  Eigen::MatrixXd Hs = H.bottomRightCorner(nk, nk);
  Hs.noalias() -= Hkm * X.leftCols(nk);
  Eigen::VectorXd gs = g.tail(nk);
  gs.noalias() -= Hkm * X.col(nk);
  Hs = 0.5 * (Hs + Hs.transpose());

  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Hs);
  const Eigen::VectorXd l = es.eigenvalues();
  const double tol = std::max(1e-300, l.cwiseAbs().maxCoeff() * 1e-14);
  int rank = 0;
  for (int i = 0; i < nk; ++i) rank += l[i] > tol ? 1 : 0;
  Eigen::MatrixXd Jp(rank, nk);
  Eigen::VectorXd ep(rank);
  for (int i = nk - rank, row = 0; i < nk; ++i, ++row) {  // eigenvalues ascend
    const double s = std::sqrt(l[i]);
    Jp.row(row) = s * es.eigenvectors().col(i).transpose();
    ep[row] = es.eigenvectors().col(i).dot(gs) / s;
  }

  std::vector<double*> kept_variable;
  std::vector<int> tangent;
  std::vector<Eigen::VectorXd> x0;
  Eigen::MatrixXd Jv(rank, nk);
  int col = 0;
  for (std::size_t i = removed.size(); i < order.size(); ++i) {
    const int t = offset[i + 1] - offset[i];
    if (t == 0) continue;  // constant blocks carry no tangent
    kept_variable.push_back(order[i]);
    tangent.push_back(t);
    x0.emplace_back(Eigen::Map<const Eigen::VectorXd>(order[i], problem.ParameterBlockSize(order[i])));
    Jv.middleCols(col, t) = Jp.middleCols(offset[i] - nm, t);
    col += t;
  }
  if (rank == 0) return nullptr;
  return std::make_unique<LinearPrior>(std::move(kept_variable), std::move(tangent), std::move(x0),
                                       Jv.leftCols(col), std::move(ep));
}

}  // namespace plumbline::estimation
