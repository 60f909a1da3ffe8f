#include "engine/dense_lu.hpp"

#include <cmath>
#include <utility>

namespace snake {

bool lu_factor(double* A, int lda, int m, int* piv) {
  for (int k = 0; k < m; ++k) {
    int p = k;
    double best = std::abs(A[k + k * lda]);
    for (int i = k + 1; i < m; ++i) {
      const double v = std::abs(A[i + k * lda]);
      if (v > best) {
        best = v;
        p = i;
      }
    }
    piv[k] = p;
    if (!(best > 0.0) || !std::isfinite(best)) return false;
    if (p != k)
      for (int j = 0; j < m; ++j) std::swap(A[k + j * lda], A[p + j * lda]);
    const double inv = 1.0 / A[k + k * lda];
    for (int i = k + 1; i < m; ++i) A[i + k * lda] *= inv;
    for (int j = k + 1; j < m; ++j) {
      const double a_kj = A[k + j * lda];
      if (a_kj == 0.0) continue;
      double* col = A + j * lda;
      const double* lk = A + k * lda;
      for (int i = k + 1; i < m; ++i) col[i] -= lk[i] * a_kj;
    }
  }
  return true;
}

void lu_solve(const double* A, int lda, int m, const int* piv, double* b) {
  for (int k = 0; k < m; ++k) std::swap(b[k], b[piv[k]]);
  for (int j = 0; j < m; ++j) {
    const double bj = b[j];
    if (bj == 0.0) continue;
    for (int i = j + 1; i < m; ++i) b[i] -= A[i + j * lda] * bj;
  }
  for (int j = m - 1; j >= 0; --j) {
    b[j] /= A[j + j * lda];
    const double bj = b[j];
    for (int i = 0; i < j; ++i) b[i] -= A[i + j * lda] * bj;
  }
}

}  // namespace snake
