// The block Thomas algorithm for a block-tridiagonal system of N x N blocks, the shape of every
// system along the joint chain: 4x4 for the joints' four bilateral rows (the joint matrix
// W_J^T M^-1 W_J, engine/joint_system.hpp, and the Newton step's joint impulses,
// engine/chain_delassus.cpp), 6x6 with implicit damping's two soft rows per joint
// (engine/joint_damping.hpp). Blocks j = 0..nj-1:
//   A_(j,j-1) x_(j-1) + A_jj x_j + A_(j,j+1) x_(j+1) = b_j.
// Factor, row by row: D'_j = A_jj - A_(j,j-1) X_(j-1), X_j = D'_j^-1 A_(j,j+1); solve: forward
// y_j = D'_j^-1 (b_j - A_(j,j-1) y_(j-1)), back x_j = y_j - X_j x_(j+1). O(nj); the inverse of
// each D'_j is the caller's choice (engine/dense_lu.hpp). No allocation after resize().
#pragma once

#include <Eigen/Core>
#include <vector>

namespace snake {

template <int N>
class BlockThomas {
 public:
  using Block = Eigen::Matrix<double, N, N>;
  using Vec = Eigen::Matrix<double, N, 1>;

  void resize(int nj) {
    const auto n = static_cast<std::size_t>(nj);
    lower_.resize(n);
    D_inv_.resize(n);
    X_.resize(n);
  }

  // Factoring row j (rows in increasing order):
  /// Keeps A_(j,j-1), j >= 1.
  void set_lower(int j, const Block& A_lower) { lower_[j] = A_lower; }
  /// D -= A_(j,j-1) X_(j-1): A_jj on entry, D'_j on return (nothing for j = 0).
  void eliminate(int j, Block& D) const {
    if (j > 0) D.noalias() -= lower_[j] * X_[j - 1];
  }
  /// Keeps D'_j^-1.
  void set_pivot_inverse(int j, const Block& D_inv) { D_inv_[j] = D_inv; }
  /// X_j = D'_j^-1 A_(j,j+1), j < nj - 1, with the caller's copy of D'_j^-1 (the one given to
  /// set_pivot_inverse): the factoring sweep keeps it at hand instead of reading it back.
  void set_upper(int j, const Block& D_inv, const Block& A_upper) {
    X_[j].noalias() = D_inv * A_upper;
  }

  const Block& lower(int j) const { return lower_[j]; }
  const Block& pivot_inverse(int j) const { return D_inv_[j]; }
  const Block& X(int j) const { return X_[j]; }

  /// The forward step of row j: y_j = D'_j^-1 (r - A_(j,j-1) y_(j-1)) for r = b_j (y_prev
  /// unused for j = 0). Callers that factor and solve in one sweep call it row by row.
  template <class Prev>
  Vec forward_row(int j, Vec r, const Prev& y_prev) const {
    return forward_row(j, D_inv_[j], r, y_prev);
  }
  /// The same with the caller's copy of D'_j^-1 (as set_upper).
  template <class Prev>
  Vec forward_row(int j, const Block& D_inv, Vec r, const Prev& y_prev) const {
    return forward_step(lower_.data(), j, D_inv, r, y_prev);
  }
  /// The back substitution x_j = y_j - X_j x_(j+1): x(j) gives block j, y_j on entry.
  template <class Blocks>
  void back(int nj, Blocks&& x) const {
    // The blocks through a local pointer: Eigen's packet stores may alias anything, so X_'s
    // data pointer would be reloaded after every store.
    const Block* X = X_.data();
    for (int j = nj - 2; j >= 0; --j) x(j).noalias() -= X[j] * x(j + 1);
  }
  /// Solves A x = b: rhs(j) gives b_j (an N-vector, computed or read), x(j) block j of the
  /// solution (a writable N-vector or Eigen block; it may hold b: rhs(j) is read first).
  template <class Rhs, class Blocks>
  void solve(int nj, Rhs&& rhs, Blocks&& x) const {
    const Block* lower = lower_.data();  // through local pointers, as in back()
    const Block* D_inv = D_inv_.data();
    for (int j = 0; j < nj; ++j)
      x(j) = forward_step(lower, j, D_inv[j], rhs(j), x(j > 0 ? j - 1 : 0));
    back(nj, x);
  }

 private:
  // The forward step of row j with the blocks A_(j,j-1) at `lower` (forward_row and solve).
  template <class Prev>
  static Vec forward_step(const Block* lower, int j, const Block& D_inv, Vec r,
                          const Prev& y_prev) {
    if (j > 0) r.noalias() -= lower[j] * y_prev;
    return D_inv * r;
  }

  std::vector<Block> lower_;  // A_(j,j-1), j >= 1
  std::vector<Block> D_inv_;  // D'_j^-1
  std::vector<Block> X_;      // D'_j^-1 A_(j,j+1), j < nj - 1
};

using BlockThomas4 = BlockThomas<4>;  // the joints' bilateral rows
using BlockThomas6 = BlockThomas<6>;  // with implicit damping's two soft rows per joint

}  // namespace snake
