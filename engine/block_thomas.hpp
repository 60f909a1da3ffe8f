// The block Thomas algorithm for a block-tridiagonal system of N x N blocks, the shape of every
// system along the joint chain: 4x4 for the joints' four bilateral rows (the joint matrix
// W_J^T M^-1 W_J, engine/joint_system.hpp, and the Newton step's joint impulses,
// engine/chain_delassus.cpp), 6x6 with implicit damping's two soft rows per joint
// (engine/joint_damping.hpp). Blocks j = 0..nj-1:
//   A_(j,j-1) x_(j-1) + A_jj x_j + A_(j,j+1) x_(j+1) = b_j.
//
// Elimination order: twisted ("burn at both ends"). Each row's pivot D'_j and its inverse
// depend on the row eliminated before it, so a sweep from joint 0 to joint nj-1 is one serial
// chain of nj 4x4 inverses and products, and on a core that runs the rest at high IPC that
// chain sets the time. Here rows are eliminated from both ends towards a meeting row m
// (meet(), nj / 2 by default): head rows j < m against their predecessor, tail rows j > m
// against their successor, the two in the same loop iteration (for_each_row) so that their
// independent chains, each half as long, overlap in the out-of-order core; then row m against
// both. Factor:
//   head j < m:  D'_j = A_jj - A_(j,j-1) X_(j-1),  X_j = D'_j^-1 A_(j,j+1)
//   tail j > m:  D'_j = A_jj - A_(j,j+1) X_(j+1),  X_j = D'_j^-1 A_(j,j-1)
//   meet m:      D'_m = A_mm - A_(m,m-1) X_(m-1) - A_(m,m+1) X_(m+1)
// solve: forward y_j = D'_j^-1 (b_j - A_(j,j-1) y_(j-1)) (head), D'_j^-1 (b_j - A_(j,j+1)
// y_(j+1)) (tail), x_m = D'_m^-1 (b_m - both); back from m outwards, x_j = y_j - X_j x_(j+-1).
// O(nj). meet = nj - 1 is the one-sided order (all rows head rows). For a symmetric A this is
// A = N Delta N^T with N unit, N_(j,j-1) = X_(j-1)^T (j <= m), N_(j,j+1) = X_(j+1)^T (j >= m),
// Delta = diag(D'_j) (JointSystem::forward). The inverse of each D'_j is the caller's choice
// (engine/dense_lu.hpp). No allocation after resize(). Measured: docs/measurements.md, thomas.
#pragma once

#include <Eigen/Core>
#include <algorithm>
#include <type_traits>
#include <vector>

namespace snake {

/// Which neighbours a row is eliminated against (BlockThomas): its predecessor (head), its
/// successor (tail), both (the meeting row). A compile-time tag: for_each_row's two rows in one
/// iteration are straight-line code.
enum BlockThomasSide { kHeadRow, kTailRow, kMeetRow };
template <int S>
using BlockThomasRow = std::integral_constant<int, S>;

template <int N>
class BlockThomas {
 public:
  using Block = Eigen::Matrix<double, N, N>;
  using Vec = Eigen::Matrix<double, N, 1>;

  void resize(int nj) { resize(nj, nj / 2); }
  /// nj rows meeting at row `meet` (0 <= meet < nj; nj - 1: the one-sided order).
  void resize(int nj, int meet) {
    nj_ = std::max(nj, 0);
    meet_ = nj_ > 0 ? std::clamp(meet, 0, nj_ - 1) : 0;
    const auto n = static_cast<std::size_t>(nj_);
    lower_.resize(n);
    upper_.resize(n);
    D_inv_.resize(n);
    X_.resize(n);
  }
  int size() const { return nj_; }
  int meet() const { return meet_; }

  /// Calls row(j, side) for every row in the elimination order: head row s and tail row
  /// nj-1-s in one iteration, the rows left on the longer side, then the meeting row. The
  /// caller's row factors (eliminate, set_pivot_inverse, set_X) and may forward-solve row j.
  /// Inline by force, and so should `row` be (__attribute__((always_inline)) on the lambda):
  /// as calls, the rows' blocks go through memory and the two chains no longer overlap.
  template <class Row>
  EIGEN_ALWAYS_INLINE void for_each_row(Row&& row) const {
    const int m = meet_, nt = nj_ - 1 - m, both = std::min(m, nt);
    int s = 0;
    for (; s < both; ++s) {
      row(s, BlockThomasRow<kHeadRow>{});
      row(nj_ - 1 - s, BlockThomasRow<kTailRow>{});
    }
    for (int h = s; h < m; ++h) row(h, BlockThomasRow<kHeadRow>{});
    for (int t = s; t < nt; ++t) row(nj_ - 1 - t, BlockThomasRow<kTailRow>{});
    if (nj_ > 0) row(m, BlockThomasRow<kMeetRow>{});
  }

  /// Keeps A_(j,j-1): needed for 1 <= j <= meet (head rows and the meeting row).
  void set_lower(int j, const Block& A_lower) { lower_[j] = A_lower; }
  /// Keeps A_(j,j+1): needed for meet <= j <= nj - 2 (tail rows and the meeting row).
  void set_upper(int j, const Block& A_upper) { upper_[j] = A_upper; }
  /// D -= the eliminated neighbours' terms: A_jj on entry, D'_j on return.
  template <int S>
  EIGEN_ALWAYS_INLINE void eliminate(int j, Block& D, BlockThomasRow<S>) const {
    if constexpr (S != kTailRow)
      if (j > 0) D.noalias() -= lower_[j] * X_[j - 1];
    if constexpr (S != kHeadRow)
      if (j + 1 < nj_) D.noalias() -= upper_[j] * X_[j + 1];
  }
  /// Keeps D'_j^-1.
  void set_pivot_inverse(int j, const Block& D_inv) { D_inv_[j] = D_inv; }
  /// X_j = D'_j^-1 A_inner for a head row (A_inner = A_(j,j+1)) or a tail row (A_(j,j-1)),
  /// with the caller's copy of D'_j^-1 (the one given to set_pivot_inverse): the factoring
  /// sweep keeps it at hand instead of reading it back. Nothing for the meeting row.
  void set_X(int j, const Block& D_inv, const Block& A_inner) { X_[j].noalias() = D_inv * A_inner; }

  const Block& lower(int j) const { return lower_[j]; }
  const Block& upper(int j) const { return upper_[j]; }
  const Block& pivot_inverse(int j) const { return D_inv_[j]; }
  const Block& X(int j) const { return X_[j]; }

  /// The forward step of row j for r = b_j: y(i) gives the neighbours' y_i (those eliminated
  /// before row j). Callers that factor and solve in one sweep call it in for_each_row.
  template <int S, class Y>
  Vec forward_row(int j, const Block& D_inv, Vec r, const Y& y, BlockThomasRow<S> side) const {
    return forward_step(lower_.data(), upper_.data(), j, D_inv, r, y, side);
  }
  /// The back substitution from the meeting row outwards, x_j = y_j - X_j x_(j+-1): x(j) gives
  /// block j, y_j on entry (the meeting row's x_m already final).
  template <class Blocks>
  void back(Blocks&& x) const {
    // The blocks through a local pointer: Eigen's packet stores may alias anything, so X_'s
    // data pointer would be reloaded after every store.
    const Block* X = X_.data();
    const int m = meet_, nt = nj_ - 1 - m, both = std::min(m, nt);
    int s = 1;
    for (; s <= both; ++s) {
      x(m - s).noalias() -= X[m - s] * x(m - s + 1);
      x(m + s).noalias() -= X[m + s] * x(m + s - 1);
    }
    for (int h = s; h <= m; ++h) x(m - h).noalias() -= X[m - h] * x(m - h + 1);
    for (int t = s; t <= nt; ++t) x(m + t).noalias() -= X[m + t] * x(m + t - 1);
  }
  /// Solves A x = b: rhs(j) gives b_j (an N-vector, computed or read), x(j) block j of the
  /// solution (a writable N-vector or Eigen block; it may hold b: rhs(j) is read first).
  template <class Rhs, class Blocks>
  void solve(Rhs&& rhs, Blocks&& x) const {
    const Block* lower = lower_.data();  // through local pointers, as in back()
    const Block* upper = upper_.data();
    const Block* D_inv = D_inv_.data();
    for_each_row([&](int j, auto side) __attribute__((always_inline)) {
      x(j) = forward_step(lower, upper, j, D_inv[j], rhs(j), x, side);
    });
    back(x);
  }

 private:
  // The forward step of row j with the blocks A_(j,j-1) at `lower`, A_(j,j+1) at `upper`.
  template <int S, class Y>
  EIGEN_ALWAYS_INLINE Vec forward_step(const Block* lower, const Block* upper, int j,
                                       const Block& D_inv, Vec r, const Y& y,
                                       BlockThomasRow<S>) const {
    if constexpr (S != kTailRow)
      if (j > 0) r.noalias() -= lower[j] * y(j - 1);
    if constexpr (S != kHeadRow)
      if (j + 1 < nj_) r.noalias() -= upper[j] * y(j + 1);
    return D_inv * r;
  }

  int nj_ = 0, meet_ = 0;
  std::vector<Block> lower_;  // A_(j,j-1), 1 <= j <= meet
  std::vector<Block> upper_;  // A_(j,j+1), meet <= j <= nj - 2
  std::vector<Block> D_inv_;  // D'_j^-1
  std::vector<Block> X_;      // D'_j^-1 A_(j,j+1) (head rows), D'_j^-1 A_(j,j-1) (tail rows)
};

using BlockThomas4 = BlockThomas<4>;  // the joints' bilateral rows
using BlockThomas6 = BlockThomas<6>;  // with implicit damping's two soft rows per joint

}  // namespace snake
