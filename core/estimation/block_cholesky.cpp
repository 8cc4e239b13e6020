#include "core/estimation/block_cholesky.hpp"

#include <algorithm>
#include <cassert>

namespace plumbline::estimation {
namespace {

void insert_sorted(std::vector<int>& v, int x) {
  auto it = std::lower_bound(v.begin(), v.end(), x);
  if (it == v.end() || *it != x) v.insert(it, x);
}

}  // namespace

void BlockCholesky::analyze(int n, const std::vector<std::pair<int, int>>& pairs, const std::vector<int>& order) {
  assert(static_cast<int>(order.size()) == n);
  n_ = n;
  node_ = order;
  pos_.assign(n, 0);
  for (int p = 0; p < n; ++p) pos_[order[p]] = p;
  upper_.assign(n, {});
  for (const auto& [i, j] : pairs) {
    assert(i != j);
    const int p = pos_[i];
    const int q = pos_[j];
    insert_sorted(upper_[std::min(p, q)], std::max(p, q));
  }
  // The elimination game: eliminating p couples every pair of its later neighbours.
  for (int p = 0; p < n; ++p) {
    const std::vector<int> nb = upper_[p];
    for (std::size_t a = 0; a < nb.size(); ++a) {
      for (std::size_t b = a + 1; b < nb.size(); ++b) insert_sorted(upper_[nb[a]], nb[b]);
    }
  }
  diag_index_.assign(n, 0);
  row_start_.assign(n, 0);
  int count = 0;
  for (int p = 0; p < n; ++p) {
    diag_index_[p] = count++;
    row_start_[p] = count;
    count += static_cast<int>(upper_[p].size());
  }
  blocks_.resize(count);
  factor_.resize(count);
  llt_.resize(n);
  updates_.clear();
  update_start_.assign(n + 1, 0);
  for (int p = 0; p < n; ++p) {
    const std::vector<int>& nb = upper_[p];
    const int base = row_start_[p];
    const int m = static_cast<int>(nb.size());
    for (int a = 0; a < m; ++a) {
      for (int b = a; b < m; ++b) {
        const int target = a == b ? diag_index_[nb[a]] : find(nb[a], nb[b]);
        updates_.insert(updates_.end(), {base + a, base + b, target});
      }
    }
    update_start_[p + 1] = static_cast<int>(updates_.size());
  }
}

int BlockCholesky::find(int p, int q) const {
  const std::vector<int>& nb = upper_[p];
  const auto it = std::lower_bound(nb.begin(), nb.end(), q);
  assert(it != nb.end() && *it == q);
  return row_start_[p] + static_cast<int>(it - nb.begin());
}

void BlockCholesky::set_zero() {
  for (Block& b : blocks_) b.setZero();
}

void BlockCholesky::multiply(const std::vector<Vector>& x, std::vector<Vector>& y) const {
  y.assign(n_, Vector::Zero());
  for (int p = 0; p < n_; ++p) {
    const int ip = node_[p];
    y[ip].noalias() += blocks_[diag_index_[p]] * x[ip];
    const std::vector<int>& nb = upper_[p];
    for (std::size_t a = 0; a < nb.size(); ++a) {
      const Block& B = blocks_[row_start_[p] + a];
      const int iq = node_[nb[a]];
      y[ip].noalias() += B * x[iq];
      y[iq].noalias() += B.transpose() * x[ip];
    }
  }
}

void BlockCholesky::scale(const std::vector<Vector>& s) {
  for (int p = 0; p < n_; ++p) {
    const Vector& sp = s[node_[p]];
    Block& D = blocks_[diag_index_[p]];
    D = sp.asDiagonal() * D * sp.asDiagonal();
    const std::vector<int>& nb = upper_[p];
    for (std::size_t a = 0; a < nb.size(); ++a) {
      Block& B = blocks_[row_start_[p] + a];
      B = sp.asDiagonal() * B * s[node_[nb[a]]].asDiagonal();
    }
  }
}

bool BlockCholesky::factorize(const std::vector<Vector>& damping) {
  factor_ = blocks_;
  if (!damping.empty()) {
    for (int p = 0; p < n_; ++p) factor_[diag_index_[p]].diagonal() += damping[node_[p]];
  }
  for (int p = 0; p < n_; ++p) {
    Eigen::LLT<Block>& llt = llt_[p];
    llt.compute(factor_[diag_index_[p]]);
    if (llt.info() != Eigen::Success) return false;
    const int begin = row_start_[p];
    const int end = begin + static_cast<int>(upper_[p].size());
    for (int k = begin; k < end; ++k) llt.matrixL().solveInPlace(factor_[k]);
    for (int u = update_start_[p]; u < update_start_[p + 1]; u += 3) {
      const Block& A = factor_[updates_[u]];
      const Block& B = factor_[updates_[u + 1]];
      factor_[updates_[u + 2]].noalias() -= A.transpose() * B;
    }
  }
  return true;
}

void BlockCholesky::solve(std::vector<Vector>& b) const {
  // U^T y = b, first position first: y_p = L_pp^-1 b_p, then b_q -= U_pq^T y_p.
  for (int p = 0; p < n_; ++p) {
    Vector& bp = b[node_[p]];
    llt_[p].matrixL().solveInPlace(bp);
    const std::vector<int>& nb = upper_[p];
    for (std::size_t a = 0; a < nb.size(); ++a) {
      b[node_[nb[a]]].noalias() -= factor_[row_start_[p] + a].transpose() * bp;
    }
  }
  // U x = y, last position first: x_p = U_pp^-1 (y_p - sum_q U_pq x_q).
  for (int p = n_ - 1; p >= 0; --p) {
    Vector& bp = b[node_[p]];
    const std::vector<int>& nb = upper_[p];
    for (std::size_t a = 0; a < nb.size(); ++a) bp.noalias() -= factor_[row_start_[p] + a] * b[node_[nb[a]]];
    llt_[p].matrixU().solveInPlace(bp);
  }
}

}  // namespace plumbline::estimation
