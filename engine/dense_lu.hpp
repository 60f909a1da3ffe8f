// A small dense LU with partial pivoting on caller-owned column-major storage (leading
// dimension lda), for the Newton matrices of the prox solver. Eigen's PartialPivLU would
// reallocate whenever the size changes, and the size changes with the active set every step.
#pragma once

namespace snake {

/// Factors the m x m top-left block of A in place (L unit lower, U upper, rows swapped as in
/// piv). Returns false on a zero or non-finite pivot.
bool lu_factor(double* A, int lda, int m, int* piv);
/// Solves A x = b with the factors of lu_factor; b is overwritten by x.
void lu_solve(const double* A, int lda, int m, const int* piv, double* b);

}  // namespace snake
