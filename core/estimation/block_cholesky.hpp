#pragma once
// A sparse symmetric positive definite matrix of 15 x 15 blocks (one block row per node of the local
// window: [dphi, dp, dv, db_a, db_g] tangent) and its Cholesky factorization, for the normal equations of
// the local smoother's dedicated solve (local_smoother.hpp).
//
// analyze() takes the block pattern (the node pairs some factor couples) and an elimination order, and
// computes the pattern of the factor by the elimination game: eliminating a node couples every pair of
// its not yet eliminated neighbours. With the nodes that only the IMU chain touches eliminated first, each
// run of them between two measurement nodes condenses into one link of those two (fill: one block per
// eliminated node), and what remains is a narrow band over the measurement nodes; the time order alone
// would fill the whole band a measurement factor spans (7 to 13 nodes in paper mode).
// factorize() is the right-looking block Cholesky H = L L^T on that pattern (L_pp = chol(H_pp),
// L_qp = H_qp L_pp^-T, H_rq -= L_rp L_qp^T), held by columns padded to 16 rows (whole packets, no
// remainder) with its own kernels: at 15 x 15 Eigen's general product and triangular solve spent most of
// their time packing and dispatching (a lazy coefficient product was slower still). solve() the two
// triangular sweeps. The assembled matrix stays untouched, so a damped retry factors it again.

#include <vector>

#include <Eigen/Core>

namespace plumbline::estimation {

class BlockCholesky {
 public:
  static constexpr int kBlock = 15;
  using Block = Eigen::Matrix<double, kBlock, kBlock>;
  using Vector = Eigen::Matrix<double, kBlock, 1>;

  /// Nodes i != j coupled in their leading rows_i and rows_j tangent components (the rest of their block
  /// of H is zero; a factor on poses alone couples 6 of 15).
  struct Coupling {
    int i;
    int j;
    int rows_i = kBlock;
    int rows_j = kBlock;
  };
  /// n block rows; the couplings in any order and with repeats; `order` a permutation of 0..n-1, the
  /// elimination order.
  void analyze(int n, const std::vector<Coupling>& couplings, const std::vector<int>& order);

  /// Zeroes the assembled matrix (keeps the pattern).
  void set_zero();
  /// The assembled diagonal block of node i.
  Block& diagonal(int i) { return blocks_[diag_index_[pos_[i]]]; }
  const Block& diagonal(int i) const { return blocks_[diag_index_[pos_[i]]]; }
  /// Adds M to the block (i, j) of the assembled matrix and M^T to (j, i); i != j, a pair of analyze().
  template <typename Derived>
  void add_coupling(int i, int j, const Eigen::MatrixBase<Derived>& M, int row = 0, int col = 0);
  /// y = H x with the assembled matrix.
  void multiply(const std::vector<Vector>& x, std::vector<Vector>& y) const;
  /// Scales the assembled matrix to S H S, S = diag(s) (s per node).
  void scale(const std::vector<Vector>& s);

  /// Factors H + diag(damping) (damping per node, may be empty for none); false if not positive definite.
  bool factorize(const std::vector<Vector>& damping);
  /// Solves (H + diag(damping)) x = b with the last factorization, in place.
  void solve(std::vector<Vector>& b) const;

  int size() const { return n_; }

 private:
  static constexpr int kRows = 16;  // kBlock + 1: whole packets
  using PaddedBlock = Eigen::Matrix<double, kRows, kBlock>;
  /// A = L L^T in place from A's lower triangle (the strict upper one zeroed); false if not positive
  /// definite.
  static bool cholesky_in_place(PaddedBlock& A, Vector& inverse_diagonal);
  /// W <- W L^-T on W's leading `rows` (the others zero).
  static void solve_transposed_in_place(const PaddedBlock& L, const Vector& inverse_diagonal, PaddedBlock& W,
                                        int rows);
  /// C -= A B^T (over the 15 columns), A and B zero below their leading rows_a and rows_b; only C's lower
  /// triangle (whole packets of it) if lower_only.
  static void subtract_product_transposed(const PaddedBlock& A, int rows_a, const PaddedBlock& B, int rows_b,
                                          PaddedBlock& C, bool lower_only);

  /// Index in blocks_ of the stored block of positions (p, q), p < q (must exist).
  int find(int p, int q) const;

  int n_ = 0;
  std::vector<int> pos_;                 // node -> position in the elimination order
  std::vector<int> node_;                // position -> node
  std::vector<std::vector<int>> upper_;  // position p -> positions q > p of its row in the factor, sorted
  std::vector<int> diag_index_;          // position -> its diagonal block in blocks_
  std::vector<int> row_start_;           // position -> index in blocks_ of (p, upper_[p][0])
  std::vector<Block> blocks_;            // the assembled matrix (its upper half) on the factor's pattern
  // L, same layout: the diagonal index holds L_pp (lower triangle), the index of (p, q) holds L_qp (rows
  // of q, columns of p); column-major, 16 rows of which the last is zero.
  using Padded = Eigen::Matrix<double, kRows, 1>;
  std::vector<PaddedBlock> factor_;
  std::vector<Vector> inverse_diagonal_;  // 1 / L_pp(i, i) per position
  std::vector<int> rows_;                 // per block of factor_: its leading rows that can be nonzero
  // For each position p, the targets of H_rq -= L_rp L_qp^T for the pairs (a <= b) of upper_[p]:
  // triples (index of L_qp, index of L_rp, target index) flattened, and where each position's begin.
  std::vector<int> updates_;
  std::vector<int> update_start_;
};

template <typename Derived>
void BlockCholesky::add_coupling(int i, int j, const Eigen::MatrixBase<Derived>& M, int row, int col) {
  const int p = pos_[i];
  const int q = pos_[j];
  if (p < q) {
    blocks_[(find(p, q))].block(row, col, M.rows(), M.cols()) += M;
  } else {
    blocks_[find(q, p)].block(col, row, M.cols(), M.rows()) += M.transpose();
  }
}

}  // namespace plumbline::estimation
