// Small dense solves, in one place (tests/engine_dense_solves_test.cpp):
//  - lu_factor / lu_solve: LU with partial pivoting of an m x m block on caller-owned
//    column-major storage (leading dimension lda), for runtime sizes: the Newton matrices of
//    the dense prox solver. Eigen's PartialPivLU would reallocate whenever the size changes,
//    and the size changes with the active set every step.
//  - pivoted_inverse4: the inverse of a 4x4 by Gauss-Jordan elimination with partial pivoting
//    (scalar, fixed size: a few hundred instructions), for the ill-conditioned joint blocks of
//    the chain's Newton solve (engine/chain_delassus.cpp). Eigen's PartialPivLU and inverse
//    cost 11 % more instructions a paper step, lu_factor and 4 lu_solve 12 % (runtime sizes, a
//    division per pivot in every solve).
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
  double a[4][8];
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) {
      a[r][c] = D(r, c);
      a[r][4 + c] = r == c ? 1.0 : 0.0;
    }
  for (int c = 0; c < 4; ++c) {
    int p = c;
    double best = std::abs(a[c][c]);
    for (int r = c + 1; r < 4; ++r) {
      const double v = std::abs(a[r][c]);
      p = v > best ? r : p;
      best = v > best ? v : best;
    }
    if (p != c)
      for (int t = 0; t < 8; ++t) std::swap(a[c][t], a[p][t]);
    const double inv = 1.0 / a[c][c];
    for (int t = 0; t < 8; ++t) a[c][t] *= inv;
    for (int r = 0; r < 4; ++r) {
      if (r == c) continue;
      const double f = a[r][c];
      for (int t = 0; t < 8; ++t) a[r][t] -= f * a[c][t];
    }
  }
  Eigen::Matrix4d X;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) X(r, c) = a[r][4 + c];
  return X;
}

/// D^-1 of a symmetric positive definite D (cofactors, one division).
inline Eigen::Matrix4d spd_inverse4(const Eigen::Matrix4d& D) { return D.inverse(); }

}  // namespace snake
