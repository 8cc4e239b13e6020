#include "core/estimation/block_cholesky.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <type_traits>
#include <utility>

namespace plumbline::estimation {
namespace {

void insert_sorted(std::vector<int>& v, int x) {
  auto it = std::lower_bound(v.begin(), v.end(), x);
  if (it == v.end() || *it != x) v.insert(it, x);
}

using Packet = Eigen::internal::packet_traits<double>::type;
constexpr int kPacket = Eigen::internal::packet_traits<double>::size;

constexpr int kColumnRows = 16;  // BlockCholesky::kRows
constexpr int kColumns = 15;     // BlockCholesky::kBlock

/// One padded column as whole packets, packets [First, Last) (the others are not touched); the bounds
/// are compile-time so the packets stay in registers.
template <int First, int Last = kColumnRows / kPacket>
struct Column {
  static_assert(kColumnRows % kPacket == 0);
  static constexpr int kPackets = kColumnRows / kPacket;
  Packet p[kPackets];
  static Column load(const double* x) {
    Column c;
    for (int i = First; i < Last; ++i) c.p[i] = Eigen::internal::ploadu<Packet>(x + i * kPacket);
    return c;
  }
  void store(double* x) const {
    for (int i = First; i < Last; ++i) Eigen::internal::pstoreu(x + i * kPacket, p[i]);
  }
  /// this -= a s
  void subtract_scaled(const double* a, double s) {
    const Packet ps = Eigen::internal::pset1<Packet>(s);
    for (int i = First; i < Last; ++i) {
      p[i] = Eigen::internal::psub(p[i], Eigen::internal::pmul(Eigen::internal::ploadu<Packet>(a + i * kPacket), ps));
    }
  }
  void scale(double s) {
    const Packet ps = Eigen::internal::pset1<Packet>(s);
    for (int i = First; i < Last; ++i) p[i] = Eigen::internal::pmul(p[i], ps);
  }
};

/// f(std::integral_constant<int, j>) for j = 0 .. kColumns - 1, unrolled.
template <typename F>
void for_each_column(F&& f) {
  [&]<int... J>(std::integer_sequence<int, J...>) { (f(std::integral_constant<int, J>{}), ...); }(
      std::make_integer_sequence<int, kColumns>{});
}

/// f(std::integral_constant<int, packets>) with the packets that hold `rows` leading rows.
template <typename F>
void with_packets(int rows, F&& f) {
  const int packets = (rows + kPacket - 1) / kPacket;
  [&]<int... N>(std::integer_sequence<int, N...>) {
    ((packets == N + 1 ? (f(std::integral_constant<int, N + 1>{}), true) : false) || ...);
  }(std::make_integer_sequence<int, kColumnRows / kPacket>{});
}

}  // namespace

bool BlockCholesky::cholesky_in_place(PaddedBlock& A, Vector& inverse_diagonal) {
  // Left-looking by columns, each held in registers from the packet of its diagonal down:
  // L_j = (A_j - sum_{k<j} L_k L_jk) / L_jj. Only the lower triangle of A is read.
  static_assert(kRows == kColumnRows && kBlock == kColumns);
  double* a = A.data();
  bool ok = true;
  for_each_column([&]<int J>(std::integral_constant<int, J>) {
    if (!ok) return;
    using Col = Column<J / kPacket>;
    double* aj = a + J * kRows;
    Col cj = Col::load(aj);
    for (int k = 0; k < J; ++k) cj.subtract_scaled(a + k * kRows, a[k * kRows + J]);
    cj.store(aj);
    const double d = aj[J];
    if (!(d > 0.0)) {
      ok = false;
      return;
    }
    const double l = std::sqrt(d);
    const double inv = 1.0 / l;
    inverse_diagonal[J] = inv;
    cj.scale(inv);
    cj.store(aj);
    aj[J] = l;
    for (int i = 0; i < J; ++i) aj[i] = 0.0;
  });
  return ok;
}

void BlockCholesky::solve_transposed_in_place(const PaddedBlock& L, const Vector& inverse_diagonal, PaddedBlock& W,
                                              int rows) {
  // W L^T = H by columns of W, left-looking: W_i = (H_i - sum_{k<i} W_k L_ik) / L_ii (its leading rows).
  double* w = W.data();
  with_packets(rows, [&]<int P>(std::integral_constant<int, P>) {
    using Col = Column<0, P>;
    for (int i = 0; i < kBlock; ++i) {
      Col ci = Col::load(w + i * kRows);
      for (int k = 0; k < i; ++k) ci.subtract_scaled(w + k * kRows, L(i, k));
      ci.scale(inverse_diagonal[i]);
      ci.store(w + i * kRows);
    }
  });
}

void BlockCholesky::subtract_product_transposed(const PaddedBlock& A, int rows_a, const PaddedBlock& B, int rows_b,
                                                PaddedBlock& C, bool lower_only) {
  // C_j -= sum_k A_k B_jk over A's leading rows and B's leading rows j (the rest are zero), one column of C
  // held in registers (from the packet of the diagonal down for a diagonal block, whose upper triangle is
  // never read).
  const double* a = A.data();
  double* c = C.data();
  with_packets(rows_a, [&]<int P>(std::integral_constant<int, P>) {
    if (!lower_only) {
      using Col = Column<0, P>;
      for (int j = 0; j < rows_b; ++j) {
        Col cj = Col::load(c + j * kRows);
        for (int k = 0; k < kBlock; ++k) cj.subtract_scaled(a + k * kRows, B(j, k));
        cj.store(c + j * kRows);
      }
      return;
    }
    for_each_column([&]<int J>(std::integral_constant<int, J>) {
      if constexpr (J / kPacket < P) {
        if (J >= rows_b) return;
        using Col = Column<J / kPacket, P>;
        Col cj = Col::load(c + J * kRows);
        for (int k = 0; k < kBlock; ++k) cj.subtract_scaled(a + k * kRows, B(J, k));
        cj.store(c + J * kRows);
      }
    });
  });
}

void BlockCholesky::analyze(int n, const std::vector<Coupling>& couplings, const std::vector<int>& order) {
  assert(static_cast<int>(order.size()) == n);
  n_ = n;
  node_ = order;
  pos_.assign(n, 0);
  for (int p = 0; p < n; ++p) pos_[order[p]] = p;
  upper_.assign(n, {});
  for (const Coupling& c : couplings) {
    assert(c.i != c.j);
    const int p = pos_[c.i];
    const int q = pos_[c.j];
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
  inverse_diagonal_.resize(n);
  // The rows of L_qp that can be nonzero: those of q the couplings touch, then those its fill brings
  // (L_rq gets the rows of L_rp), position by position, so each row's blocks are final when used.
  rows_.assign(count, kBlock);
  for (int p = 0; p < n; ++p) {
    for (std::size_t a = 0; a < upper_[p].size(); ++a) rows_[row_start_[p] + a] = 0;
  }
  for (const Coupling& c : couplings) {
    const int p = pos_[c.i];
    const int q = pos_[c.j];
    int& rows = p < q ? rows_[find(p, q)] : rows_[find(q, p)];
    rows = std::max(rows, p < q ? c.rows_j : c.rows_i);
  }
  updates_.clear();
  update_start_.assign(n + 1, 0);
  for (int p = 0; p < n; ++p) {
    const std::vector<int>& nb = upper_[p];
    const int base = row_start_[p];
    const int m = static_cast<int>(nb.size());
    for (int a = 0; a < m; ++a) {
      for (int b = a; b < m; ++b) {
        const int target = a == b ? diag_index_[nb[a]] : find(nb[a], nb[b]);
        if (a != b) rows_[target] = std::max(rows_[target], rows_[base + b]);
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
  // L starts as the lower half of H + diag(damping): the diagonal blocks, and H_qp = H_pq^T at (p, q).
  for (int p = 0; p < n_; ++p) {
    PaddedBlock& D = factor_[diag_index_[p]];
    D.topRows<kBlock>() = blocks_[diag_index_[p]];
    D.row(kBlock).setZero();
    if (!damping.empty()) D.diagonal() += damping[node_[p]];
    const int begin = row_start_[p];
    const int end = begin + static_cast<int>(upper_[p].size());
    for (int k = begin; k < end; ++k) {
      factor_[k].topRows<kBlock>() = blocks_[k].transpose();
      factor_[k].row(kBlock).setZero();
    }
  }
  for (int p = 0; p < n_; ++p) {
    if (!cholesky_in_place(factor_[diag_index_[p]], inverse_diagonal_[p])) return false;
    const PaddedBlock& L = factor_[diag_index_[p]];
    const int begin = row_start_[p];
    const int end = begin + static_cast<int>(upper_[p].size());
    for (int k = begin; k < end; ++k) solve_transposed_in_place(L, inverse_diagonal_[p], factor_[k], rows_[k]);
    for (int u = update_start_[p]; u < update_start_[p + 1]; u += 3) {
      const int qp = updates_[u];
      const int rp = updates_[u + 1];
      subtract_product_transposed(factor_[rp], rows_[rp], factor_[qp], rows_[qp], factor_[updates_[u + 2]], qp == rp);
    }
  }
  return true;
}

void BlockCholesky::solve(std::vector<Vector>& b) const {
  // By whole padded columns: L's strict upper triangle and padding row are zero, so a column's update
  // leaves the rows above its diagonal as they are (the diagonal entry itself is set after).
  // L y = b, first position first: y_p = L_pp^-1 b_p, then b_q -= L_qp y_p.
  for (int p = 0; p < n_; ++p) {
    Vector& bp = b[node_[p]];
    const PaddedBlock& L = factor_[diag_index_[p]];
    const Vector& inv = inverse_diagonal_[p];
    Padded y;
    y.head<kBlock>() = bp;
    y[kBlock] = 0.0;
    for (int j = 0; j < kBlock; ++j) {
      const double yj = y[j] * inv[j];
      y -= L.col(j) * yj;
      y[j] = yj;
    }
    bp = y.head<kBlock>();
    const std::vector<int>& nb = upper_[p];
    for (std::size_t a = 0; a < nb.size(); ++a) {
      Padded acc = Padded::Zero();
      const PaddedBlock& W = factor_[row_start_[p] + a];
      for (int k = 0; k < kBlock; ++k) acc += W.col(k) * y[k];
      b[node_[nb[a]]] -= acc.head<kBlock>();
    }
  }
  // L^T x = y, last position first: x_p = L_pp^-T (y_p - sum_q L_qp^T x_q).
  for (int p = n_ - 1; p >= 0; --p) {
    Vector& bp = b[node_[p]];
    Padded x;
    x.head<kBlock>() = bp;
    x[kBlock] = 0.0;
    const std::vector<int>& nb = upper_[p];
    for (std::size_t a = 0; a < nb.size(); ++a) {
      Padded xq;
      xq.head<kBlock>() = b[node_[nb[a]]];
      xq[kBlock] = 0.0;
      const PaddedBlock& W = factor_[row_start_[p] + a];
      for (int k = 0; k < kBlock; ++k) x[k] -= W.col(k).dot(xq);
    }
    const PaddedBlock& L = factor_[diag_index_[p]];
    const Vector& inv = inverse_diagonal_[p];
    for (int j = kBlock - 1; j >= 0; --j) {
      const double rhs = x[j];
      x[j] = 0.0;  // the rows at and above j do not take part in column j's dot
      x[j] = (rhs - L.col(j).dot(x)) * inv[j];
    }
    bp = x.head<kBlock>();
  }
}

}  // namespace plumbline::estimation
