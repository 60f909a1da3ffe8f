#include "engine/solver.hpp"

#include <algorithm>
#include <cmath>

#include "engine/prox.hpp"

namespace snake {

namespace {

using Eigen::Index;

// In-place LU with partial pivoting of the m x m top-left block of A (column-major, leading
// dimension lda). Returns false on a zero pivot.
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

}  // namespace

void ProxSolver::reserve(int m) {
  if (m <= capacity_) return;
  capacity_ = std::max(m, 2 * capacity_);
  J_.resize(capacity_, capacity_);
  gamma_.resize(capacity_);
  Phi_.resize(capacity_);
  d_.resize(capacity_);
  Lt_.resize(capacity_);
  gt_.resize(capacity_);
  Pt_.resize(capacity_);
  piv_.resize(capacity_);
}

double ProxSolver::residual(const Eigen::Ref<const Eigen::VectorXd>& Lambda,
                            const Eigen::Ref<const Eigen::VectorXd>& gamma,
                            const ContactRows* blocks, int n_blocks,
                            Eigen::Ref<Eigen::VectorXd> Phi) {
  double worst = 0.0;
  for (int b = 0; b < n_blocks; ++b) {
    const ContactRows& k = blocks[b];
    const int a = k.row;
    const double L_N = Lambda(a);
    Phi(a) = L_N - prox_R_plus(L_N - k.r_N * gamma(a));  // (60), kappa = N
    worst = std::max(worst, std::abs(Phi(a)));
    if (k.nrows == 3) {
      const Eigen::Vector2d L_T = Lambda.segment<2>(a + 1);
      const Eigen::Vector2d y = L_T - k.r_T * gamma.segment<2>(a + 1);
      Phi.segment<2>(a + 1) = L_T - prox_disk(y, k.mu * L_N);  // (60), kappa = T
      worst = std::max(worst, Phi.segment<2>(a + 1).cwiseAbs().maxCoeff());
    }
  }
  return worst;
}

bool ProxSolver::newton(const Eigen::Ref<const Eigen::MatrixXd>& G,
                        const Eigen::Ref<const Eigen::VectorXd>& c, const ContactRows* blocks,
                        int n_blocks, Eigen::Ref<Eigen::VectorXd> Lambda, const Options& opt,
                        int max_iter, SolveResult& res) {
  const Index m = G.rows();
  auto gamma = gamma_.head(m);
  auto Phi = Phi_.head(m);
  auto d = d_.head(m);
  auto Lt = Lt_.head(m);
  auto gt = gt_.head(m);
  auto Pt = Pt_.head(m);
  auto J = J_.topLeftCorner(m, m);
  // Proximal regularisation of G inside the Jacobian only: the equations stay exact, the
  // step stays finite in the null space of a singular G.
  const double eps = 1e-9 * std::max(G.diagonal().maxCoeff(), 1e-300);

  gamma.noalias() = G * Lambda;
  gamma += c;
  double r = residual(Lambda, gamma, blocks, n_blocks, Phi);
  double merit = Phi.squaredNorm();
  for (int it = 0; it < max_iter; ++it) {
    if (r <= opt.tolerance) {
      res.residual = r;
      return true;
    }
    // Jacobian dPhi/dLambda, row block by row block.
    for (int b = 0; b < n_blocks; ++b) {
      const ContactRows& k = blocks[b];
      const int a = k.row;
      const double L_N = Lambda(a);
      const double xi = L_N - k.r_N * gamma(a);
      if (xi > 0.0) {  // Phi_N = r_N gamma_N
        J.row(a) = k.r_N * G.row(a);
        J(a, a) += k.r_N * eps;
      } else {  // Phi_N = Lambda_N
        J.row(a).setZero();
        J(a, a) = 1.0;
      }
      if (k.nrows != 3) continue;
      const double rho = k.mu * L_N;
      const Eigen::Vector2d L_T = Lambda.segment<2>(a + 1);
      const Eigen::Vector2d y = L_T - k.r_T * gamma.segment<2>(a + 1);
      const double ny = y.norm();
      if (rho <= 0.0) {  // Phi_T = Lambda_T
        J.middleRows(a + 1, 2).setZero();
        J(a + 1, a + 1) = 1.0;
        J(a + 2, a + 2) = 1.0;
      } else if (ny <= rho) {  // stick: Phi_T = r_T gamma_T
        J.middleRows(a + 1, 2) = k.r_T * G.middleRows(a + 1, 2);
        J(a + 1, a + 1) += k.r_T * eps;
        J(a + 2, a + 2) += k.r_T * eps;
      } else {  // slip: Phi_T = Lambda_T - rho y/|y|
        const Eigen::Vector2d yh = y / ny;
        const Eigen::Matrix2d P = (rho / ny) * (Eigen::Matrix2d::Identity() - yh * yh.transpose());
        // dy/dLambda = E_T - r_T (G_T + eps E_T); drho/dLambda = mu e_N.
        J.middleRows(a + 1, 2).noalias() = (k.r_T * P) * G.middleRows(a + 1, 2);
        J.block(a + 1, a + 1, 2, 2) += (Eigen::Matrix2d::Identity() - P) +
                                      k.r_T * eps * P;
        J.block(a + 1, a, 2, 1) -= k.mu * yh;
      }
    }
    d = -Phi;
    if (!lu_factor(J.data(), static_cast<int>(J_.rows()), static_cast<int>(m), piv_.data()))
      break;
    lu_solve(J.data(), static_cast<int>(J_.rows()), static_cast<int>(m), piv_.data(), d.data());
    if (!d.allFinite()) break;
    // Armijo backtracking on |Phi|^2.
    double alpha = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < 30; ++ls) {
      Lt = Lambda + alpha * d;
      gt.noalias() = G * Lt;
      gt += c;
      const double rt = residual(Lt, gt, blocks, n_blocks, Pt);
      const double mt = Pt.squaredNorm();
      if (mt <= (1.0 - 1e-4 * alpha) * merit || rt <= opt.tolerance) {
        Lambda = Lt;
        gamma = gt;
        Phi = Pt;
        merit = mt;
        r = rt;
        accepted = true;
        break;
      }
      alpha *= 0.5;
    }
    ++res.iterations;
    if (!accepted) break;
  }
  res.residual = r;
  return r <= opt.tolerance;
}

void ProxSolver::gauss_seidel(const Eigen::Ref<const Eigen::MatrixXd>& G,
                              const Eigen::Ref<const Eigen::VectorXd>& c,
                              const ContactRows* blocks, int n_blocks,
                              Eigen::Ref<Eigen::VectorXd> Lambda, int sweeps) {
  for (int s = 0; s < sweeps; ++s) {
    for (int b = 0; b < n_blocks; ++b) {
      const ContactRows& k = blocks[b];
      const int a = k.row;
      const double G_aa = G(a, a);
      if (G_aa > 0.0) {
        const double g_N = G.col(a).dot(Lambda) + c(a);  // G symmetric
        Lambda(a) = prox_R_plus(Lambda(a) - g_N / G_aa);
      }
      if (k.nrows != 3) continue;
      const double G_tt = std::max(G(a + 1, a + 1), G(a + 2, a + 2));
      if (!(G_tt > 0.0)) continue;
      const Eigen::Vector2d g_T(G.col(a + 1).dot(Lambda) + c(a + 1),
                                G.col(a + 2).dot(Lambda) + c(a + 2));
      const Eigen::Vector2d y = Lambda.segment<2>(a + 1) - g_T / G_tt;
      Lambda.segment<2>(a + 1) = prox_disk(y, k.mu * Lambda(a));
    }
  }
}

SolveResult ProxSolver::solve(const Eigen::Ref<const Eigen::MatrixXd>& G,
                              const Eigen::Ref<const Eigen::VectorXd>& c,
                              const ContactRows* blocks, int n_blocks,
                              Eigen::Ref<Eigen::VectorXd> Lambda, const Options& opt) {
  SolveResult res;
  const Index m = G.rows();
  if (m == 0) {
    res.converged = true;
    return res;
  }
  if (newton(G, c, blocks, n_blocks, Lambda, opt, opt.max_iterations, res)) {
    res.converged = true;
    return res;
  }
  // Fallback: rounds of projected Gauss-Seidel, each followed by a short Newton polish.
  res.used_fallback = true;
  int budget = opt.max_fallback_iterations;
  const int round = 50;
  while (budget > 0) {
    const int sweeps = std::min(round, budget);
    gauss_seidel(G, c, blocks, n_blocks, Lambda, sweeps);
    budget -= sweeps;
    res.iterations += sweeps;
    if (newton(G, c, blocks, n_blocks, Lambda, opt, 10, res)) {
      res.converged = true;
      return res;
    }
  }
  auto gamma = gamma_.head(m);
  gamma.noalias() = G * Lambda;
  gamma += c;
  res.residual = residual(Lambda, gamma, blocks, n_blocks, Phi_.head(m));
  res.converged = res.residual <= opt.tolerance;
  return res;
}

}  // namespace snake
