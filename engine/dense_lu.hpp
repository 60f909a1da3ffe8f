// Small dense solves, in one place (tests/engine_dense_solves_test.cpp):
//  - lu_factor / lu_solve: LU with partial pivoting of an m x m block on caller-owned
//    column-major storage (leading dimension lda), for runtime sizes: the Newton matrices of
//    the dense prox solver. Eigen's PartialPivLU would reallocate whenever the size changes,
//    and the size changes with the active set every step.
//  - pivoted_inverse4: the inverse of a 4x4 by Gauss-Jordan elimination with partial pivoting
//    (fixed size, on whole rows of [D | I], two 256-bit vectors each), for the ill-conditioned
//    joint blocks of the chain's Newton solve (engine/chain_delassus.cpp). Eigen's PartialPivLU
//    and inverse cost 11 % more instructions a paper step, lu_factor and 4 lu_solve 12 %
//    (runtime sizes, a division per pivot in every solve); the entry-by-entry version of the
//    same elimination 1 % (docs/measurements.md).
//  - spd_inverse4: the inverse of a symmetric positive definite 4x4 (Eigen's cofactor
//    inverse, one division), for the joint matrix's blocks (engine/joint_system.cpp), which
//    are well conditioned.
// The 4x4 inverses are inline: their callers' arithmetic (and the pinned trajectory bytes)
// is what it was when they lived in those files.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>
#include <cmath>
#include <utility>

namespace snake {

/// Factors the m x m top-left block of A in place (L unit lower, U upper, rows swapped as in
/// piv). Returns false on a zero or non-finite pivot.
bool lu_factor(double* A, int lda, int m, int* piv);
/// Solves A x = b with the factors of lu_factor; b is overwritten by x.
void lu_solve(const double* A, int lda, int m, const int* piv, double* b);

/// D^-1 by Gauss-Jordan elimination with partial pivoting (no singularity check: a zero pivot
/// gives non-finite entries, which the caller's finiteness check catches).
inline Eigen::Matrix4d pivoted_inverse4(const Eigen::Matrix4d& D) {
  // Rows [D | I] of 8 doubles (two 256-bit vectors each): the row operations are whole-vector
  // operations, each entry the same arithmetic as entry by entry.
  using Row = Eigen::Matrix<double, 1, 8>;
  Eigen::Matrix<double, 4, 8, Eigen::RowMajor> a;
  a.leftCols<4>() = D;
  a.rightCols<4>().setIdentity();
  for (int c = 0; c < 4; ++c) {
    int p = c;
    double best = std::abs(a(c, c));
    for (int r = c + 1; r < 4; ++r) {
      const double v = std::abs(a(r, c));
      p = v > best ? r : p;
      best = v > best ? v : best;
    }
    if (p != c) a.row(c).swap(a.row(p));
    const double inv = 1.0 / a(c, c);
    a.row(c) *= inv;
    const Row rc = a.row(c);
    for (int r = 0; r < 4; ++r) {
      if (r == c) continue;
      const double f = a(r, c);
      a.row(r) -= f * rc;
    }
  }
  return a.rightCols<4>();
}

/// D^-1 of a symmetric positive definite D (cofactors, one division).
inline Eigen::Matrix4d spd_inverse4(const Eigen::Matrix4d& D) { return D.inverse(); }

}  // namespace snake
