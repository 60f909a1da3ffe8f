#include "engine/solver.hpp"

#include <algorithm>
#include <cmath>

#include "engine/prox.hpp"
#include "engine/solver_trace.hpp"

namespace snake {

using Eigen::Index;

namespace {
thread_local SolverTrace* trace_ = nullptr;  // engine/solver_trace.hpp (measurements only)
}  // namespace

SolverTrace* set_solver_trace(SolverTrace* t) {
  SolverTrace* old = trace_;
  trace_ = t;
  return old;
}

void ProxSolver::reserve(int m) {
  if (m <= capacity_) return;
  capacity_ = std::max(m, 2 * capacity_);
  gamma_.resize(capacity_);
  Phi_.resize(capacity_);
  d_.resize(capacity_);
  dg_.resize(capacity_);
  Lt_.resize(capacity_);
  gt_.resize(capacity_);
  Pt_.resize(capacity_);
  D_a_.resize(capacity_);
  D_b_.resize(capacity_);
  mode_.resize(capacity_);
  centre_.resize(capacity_);
  D_p_.resize(capacity_);
  mode_now_.resize(capacity_);
  mode_trial_.resize(capacity_);
}

namespace {

// The branch of (60) that contact k is on: kNormalActive when Lambda_N - r_N gamma_N > 0
// (compressive), and kStick or kSlip for the friction law (neither: no friction force, rho <= 0
// or no friction rows). The Newton matrix is constant on a branch for the normal law and for
// stick; the Jacobian and the chord steps' test both read it from here.
constexpr unsigned char kNormalActive = 1, kStick = 2, kSlip = 4, kBackwardHalf = 8;
// Not a branch: in mode_ only, a contact whose normal row the Newton matrix holds at the
// inactive law for the rest of the solve (see the hold in ProxSolver::newton).
constexpr unsigned char kHeld = 16;

// The fallback (ProxSolver::solve): Gauss-Seidel sweeps before the proximal-point stage, that
// stage's budget of Newton iterations, its subproblems' iterations, and its weight eps_p
// relative to G's diagonal scale (start, least, largest; docs/measurements.md).
constexpr int kFirstSweeps = 500;
constexpr int kProximalBudget = 3000;
constexpr int kProximalInner = 20;
constexpr double kProximalStart = 1e-3, kProximalMin = 1e-8, kProximalMax = 1e-1;

int worst_block(const Eigen::Ref<const Eigen::VectorXd>& Phi, const ContactRows* blocks,
                int n_blocks) {
  int w = -1;
  double worst = -1.0;
  for (int b = 0; b < n_blocks; ++b) {
    const double p = Phi.segment(blocks[b].row, blocks[b].nrows).cwiseAbs().maxCoeff();
    if (p > worst) worst = p, w = b;
  }
  return w;
}

void trace(SolverTraceIteration::Kind kind, const SolveResult& res, double r, double alpha,
           double eps, const Eigen::Ref<const Eigen::VectorXd>& Phi, const ContactRows* blocks,
           int n_blocks, int mode_changes) {
  SolverTraceIteration t;
  t.kind = kind;
  t.iteration = res.iterations;
  t.residual = r;
  t.alpha = alpha;
  t.eps = eps;
  t.worst_block = worst_block(Phi, blocks, n_blocks);
  t.mode_changes = mode_changes;
  trace_->iteration(t);
}

// The friction law (60) on the ellipse E = {Lambda_T : |S^-1 Lambda_T| <= mu Lambda_N},
// S = diag(s1, s2), in the metric that maps it onto a disk: with Lambda' = S^-1 Lambda_T and
// gamma' = S gamma_T (the dissipation Lambda_T^T gamma_T = Lambda'^T gamma' is unchanged),
//   -gamma_T in N_E(Lambda_T)  <=>  Lambda' = prox_disk(mu Lambda_N)(Lambda' - r_T gamma'),
// so Phi_T = S (Lambda' - prox_disk(y')) with y' = S^-1 Lambda_T - r_T S gamma_T. This is the
// law of maximum dissipation on the ellipse; with s1 = s2 = 1 it is Coulomb's disk, and the
// code below then does exactly the isotropic arithmetic.
bool anisotropic(const ContactRows& k) { return k.s1 != 1.0 || k.s2 != 1.0 || k.s1b != k.s1; }
bool scales(const ContactRows& k) { return k.s1b != k.s1; }
// !anisotropic(k) in one test without branches (the residual's and the Jacobian's common case).
bool isotropic(const ContactRows& k) {
  return static_cast<bool>((k.s1 == 1.0) & (k.s2 == 1.0) & (k.s1b == 1.0));
}

// Scales (k.s1b != k.s1): the friction set is the union of two half-ellipses, semi-axis mu s1
// lambda_N toward -t1, mu s1b lambda_N toward +t1, mu s2 lambda_N across; convex, and smooth
// where the halves meet (both have the tangent of t1 at (0, +-mu s2 lambda_N)). The law there is
// the ellipse's law of the half the force lies in, and the half is the sign of
//   t = Lambda_1 - c gamma_1,  c = r_T s1 s1b
// (at a solution: sliding toward +t1, gamma_1 > 0, needs Lambda_1 <= 0, so t < 0; sliding
// toward -t1 the other way; sticking, gamma = 0, t is Lambda_1 itself; every root of the
// residual so chosen solves the law on the union, since the normal of the wrong half at a point
// of it points the wrong way along t1). Each half takes the prox parameter c / s^2, so that
// y'_1 = t / s on both halves: the residual of a slip stays continuous where the half changes.
// Returns the rows of the ellipse of that half (the rows themselves without scales).
ContactRows half_rows(const ContactRows& k, double L_1, double g_1) {
  if (k.s1b == k.s1) return k;
  ContactRows h = k;
  const double c = k.r_T * k.s1 * k.s1b;
  h.s1 = L_1 - c * g_1 < 0.0 ? k.s1 : k.s1b;
  h.s1b = h.s1;
  h.r_T = c / (h.s1 * h.s1);
  return h;
}

Eigen::Vector2d scaled_argument(const ContactRows& k, const Eigen::Vector2d& L_T,
                                const Eigen::Vector2d& g_T) {
  if (!anisotropic(k)) return L_T - k.r_T * g_T;
  return Eigen::Vector2d(L_T(0) / k.s1 - k.r_T * k.s1 * g_T(0),
                         L_T(1) / k.s2 - k.r_T * k.s2 * g_T(1));
}

unsigned char contact_mode(const ContactRows& rows, const Eigen::Ref<const Eigen::VectorXd>& Lambda,
                           const Eigen::Ref<const Eigen::VectorXd>& gamma) {
  const int a = rows.row;
  unsigned char mode = Lambda(a) - rows.r_N * gamma(a) > 0.0 ? kNormalActive : 0;
  if (rows.nrows != 3) return mode;
  const ContactRows k = half_rows(rows, Lambda(a + 1), gamma(a + 1));
  if (k.s1 != rows.s1) mode |= kBackwardHalf;  // a change of half is a change of branch
  const double rho = k.mu * Lambda(a);
  if (rho <= 0.0) return mode;
  const Eigen::Vector2d y = scaled_argument(k, Lambda.segment<2>(a + 1), gamma.segment<2>(a + 1));
  return mode | (y.norm() <= rho ? kStick : kSlip);
}

// The tangent rows of the Newton matrix on the ellipse, from Phi_T = S Phi'(S^-1 Lambda_T,
// S gamma_T) with Phi' the disk's law: stick Phi_T = r_T S^2 gamma_T; slip
// dPhi_T = (I - S P S^-1) dLambda_T + r_T S P S dgamma_T - mu S y'/|y'| dLambda_N,
// P = rho/|y'| (I - yh yh^T); the proximal term eps enters as in the isotropic law.
void ellipse_jacobian(const ContactRows& rows, unsigned char mode,
                      const Eigen::Ref<const Eigen::VectorXd>& Lambda,
                      const Eigen::Ref<const Eigen::VectorXd>& gamma, double eps,
                      Eigen::Matrix3d& Da, Eigen::Matrix3d& Db) {
  const int a = rows.row;
  const ContactRows k = half_rows(rows, Lambda(a + 1), gamma(a + 1));  // scales: its half
  const Eigen::Vector2d s(k.s1, k.s2);
  if (mode & kStick) {
    const Eigen::Matrix2d S2 = (k.r_T * s.cwiseProduct(s)).asDiagonal();
    Db.bottomRightCorner<2, 2>() = S2;
    Da.bottomRightCorner<2, 2>() = eps * S2;
  } else if (mode & kSlip) {
    const double rho = k.mu * Lambda(a);
    const Eigen::Vector2d y = scaled_argument(k, Lambda.segment<2>(a + 1), gamma.segment<2>(a + 1));
    const double ny = y.norm();
    const Eigen::Vector2d yh = y / ny;
    const Eigen::Matrix2d P = (rho / ny) * (Eigen::Matrix2d::Identity() - yh * yh.transpose());
    const Eigen::Matrix2d SPS = s.asDiagonal() * P * s.asDiagonal();
    const Eigen::Matrix2d SPSi = s.asDiagonal() * P * s.cwiseInverse().asDiagonal();
    Db.bottomRightCorner<2, 2>() = k.r_T * SPS;
    Da.bottomRightCorner<2, 2>() = (Eigen::Matrix2d::Identity() - SPSi) + k.r_T * eps * SPS;
    Da.block<2, 1>(1, 0) = -k.mu * s.cwiseProduct(yh);
  } else {
    Da.bottomRightCorner<2, 2>().setIdentity();
  }
}

// The proximal subproblem of the fallback's proximal-point stage as a Delassus operator:
// gamma = G Lambda + c + eps_p (Lambda - centre), i.e. G + eps_p I; its Newton matrix
// D_a + D_b (G + eps_p I) = (D_a + eps_p D_b) + D_b G is the operator's with D_a shifted, and
// dgamma gains eps_p d. No dense G: the stage runs no Gauss-Seidel.
class ProximalOperator final : public DelassusOperator {
 public:
  ProximalOperator(DelassusOperator& op, double eps_p,
                   const Eigen::Ref<const Eigen::VectorXd>& centre, Eigen::Matrix3d* D_p)
      : op_(op), eps_p_(eps_p), centre_(centre), D_p_(D_p) {}
  int rows() const override { return op_.rows(); }
  void gamma(const Eigen::Ref<const Eigen::VectorXd>& Lambda,
             Eigen::Ref<Eigen::VectorXd> gamma) override {
    op_.gamma(Lambda, gamma);
    gamma += eps_p_ * (Lambda - centre_);
  }
  bool solve_newton(const NewtonBlocks& J, const Eigen::Ref<const Eigen::VectorXd>& rhs,
                    Eigen::Ref<Eigen::VectorXd> d, Eigen::Ref<Eigen::VectorXd> dgamma) override {
    for (int k = 0; k < J.n_blocks; ++k) D_p_[k] = J.D_a[k] + eps_p_ * J.D_b[k];
    const NewtonBlocks Jp{J.blocks, J.n_blocks, D_p_, J.D_b};
    if (!op_.solve_newton(Jp, rhs, d, dgamma)) return false;
    dgamma += eps_p_ * d;
    return true;
  }
  bool resolve_newton(const Eigen::Ref<const Eigen::VectorXd>& rhs, Eigen::Ref<Eigen::VectorXd> d,
                      Eigen::Ref<Eigen::VectorXd> dgamma) override {
    if (!op_.resolve_newton(rhs, d, dgamma)) return false;
    dgamma += eps_p_ * d;
    return true;
  }
  double diagonal_scale() const override { return op_.diagonal_scale(); }
  Eigen::Ref<const Eigen::MatrixXd> dense_G() override { return op_.dense_G().topLeftCorner(0, 0); }
  Eigen::Ref<const Eigen::VectorXd> offset() const override { return op_.offset().head(0); }

 private:
  DelassusOperator& op_;
  double eps_p_;
  Eigen::Ref<const Eigen::VectorXd> centre_;
  Eigen::Matrix3d* D_p_;
};

}  // namespace

double ProxSolver::residual(const Eigen::Ref<const Eigen::VectorXd>& Lambda,
                            const Eigen::Ref<const Eigen::VectorXd>& gamma,
                            const ContactRows* blocks, int n_blocks,
                            Eigen::Ref<Eigen::VectorXd> Phi) {
  return residual_modes(Lambda, gamma, blocks, n_blocks, Phi, nullptr);
}

// The residual, and (modes not null) each contact's branch of (60) at the same point, from the
// same arithmetic as contact_mode: the Newton matrix and the chord steps' test read them instead
// of evaluating every contact's prox argument a second time (scales: contact_mode itself, since
// its half-ellipse's argument is formed differently).
double ProxSolver::residual_modes(const Eigen::Ref<const Eigen::VectorXd>& Lambda,
                                  const Eigen::Ref<const Eigen::VectorXd>& gamma,
                                  const ContactRows* blocks, int n_blocks,
                                  Eigen::Ref<Eigen::VectorXd> Phi, unsigned char* modes) {
  double worst = 0.0;
  for (int b = 0; b < n_blocks; ++b) {
    const ContactRows& k = blocks[b];
    const int a = k.row;
    const double L_N = Lambda(a);
    const double x_N = L_N - k.r_N * gamma(a);
    Phi(a) = L_N - prox_R_plus(x_N);  // (60), kappa = N
    unsigned char mode = x_N > 0.0 ? kNormalActive : 0;
    worst = std::max(worst, std::abs(Phi(a)));
    if (k.nrows == 3) {
      const Eigen::Vector2d L_T = Lambda.segment<2>(a + 1);
      if (scales(k)) {  // the half-ellipses' prox (engine/prox.hpp) in the half's metric
        const ContactRows h = half_rows(k, L_T(0), gamma(a + 1));
        const Eigen::Vector2d x(L_T(0) - h.r_T * h.s1 * h.s1 * gamma(a + 1),
                                L_T(1) - h.r_T * h.s2 * h.s2 * gamma(a + 2));
        Phi.segment<2>(a + 1) = L_T - prox_scales(x, k.mu * L_N, k.s1, k.s1b, k.s2);
        if (modes) mode = contact_mode(k, Lambda, gamma);
      } else {
        const Eigen::Vector2d g_T = gamma.segment<2>(a + 1);
        DiskBranch branch;
        if (anisotropic(k)) {
          const Eigen::Vector2d p = prox_disk(scaled_argument(k, L_T, g_T), k.mu * L_N, branch);
          Phi.segment<2>(a + 1) =
              L_T - Eigen::Vector2d(k.s1 * p(0), k.s2 * p(1));  // on the ellipse
        } else {
          const Eigen::Vector2d y = L_T - k.r_T * g_T;
          Phi.segment<2>(a + 1) = L_T - prox_disk(y, k.mu * L_N, branch);  // (60), kappa = T
        }
        mode |= branch == kDiskInside ? kStick : branch == kDiskBoundary ? kSlip : 0;
      }
      worst = std::max(worst, Phi.segment<2>(a + 1).cwiseAbs().maxCoeff());
    }
    if (modes) modes[b] = mode;
  }
  return worst;
}

bool ProxSolver::newton(DelassusOperator& op, const ContactRows* blocks, int n_blocks,
                        Eigen::Ref<Eigen::VectorXd> Lambda, const StepOptions& opt, int max_iter,
                        SolveResult& res) {
  const Index m = op.rows();
  // gamma, Phi and their trial values gt, Pt: an accepted trial point swaps the vectors (their
  // storage), where it was copied.
  auto gamma = [&] { return gamma_.head(m); };
  auto Phi = [&] { return Phi_.head(m); };
  auto d = d_.head(m);
  auto dg = dg_.head(m);
  auto Lt = Lt_.head(m);
  auto gt = [&] { return gt_.head(m); };
  auto Pt = [&] { return Pt_.head(m); };
  // Proximal regularisation of G inside the Jacobian only: the equations stay exact, the
  // step stays finite in the null space of a singular G. Adapted as in Levenberg-Marquardt:
  // eps_min while full steps are taken (the easy steps keep their quadratic convergence);
  // tenfold more after a step the line search had to shorten or could not take (then retried),
  // up to eps_max, since near a singular Jacobian (redundant contacts sliding close to the stick
  // boundary, rolling contacts) the barely regularised Newton direction is too long for the
  // line search and the iteration crawls; tenfold less after each full step.
  const double scale = std::max(op.diagonal_scale(), 1e-300);
  const double eps_min = 1e-9 * scale, eps_max = 1e-4 * scale;
  double eps = eps_min;
  const NewtonBlocks J{blocks, n_blocks, D_a_.data(), D_b_.data()};

  std::fill_n(mode_.begin(), n_blocks, static_cast<unsigned char>(0));  // no contact held
  // mode_now_: each contact's branch at (Lambda, gamma), from the residual that gave Phi;
  // mode_trial_: the same for the trial point of Pt.
  unsigned char* now = mode_now_.data();
  unsigned char* trial = mode_trial_.data();
  op.gamma(Lambda, gamma());
  double r = residual_modes(Lambda, gamma(), blocks, n_blocks, Phi(), now);
  double merit = Phi().squaredNorm();
  bool exact = true;      // gamma from op.gamma, not from the affine updates of the line search
  bool chord_ok = false;  // a chord step may be tried next
  for (int it = 0; it <= max_iter; ++it) {
    if (r <= opt.tolerance) {
      if (exact) {
        res.residual = r;
        return true;
      }
      // Converged on the updated gamma: confirm on the exact one (rounding in the updates).
      op.gamma(Lambda, gamma());
      exact = true;
      r = residual_modes(Lambda, gamma(), blocks, n_blocks, Phi(), now);
      merit = Phi().squaredNorm();
      if (r <= opt.tolerance) {
        res.residual = r;
        return true;
      }
    }
    if (it == max_iter || stopped()) break;
    // A chord step: the factored Newton matrix again, when the last full step converged fast
    // and no contact has changed mode since (the matrices then differ only through the slip
    // directions, by about that step). Taken only if it reduces the residual tenfold.
    if (chord_ok && opt.chord_steps) {
      chord_ok = false;
      bool same = true;
      for (int b = 0; b < n_blocks && same; ++b) same = now[b] == (mode_[b] & ~kHeld);
      Pt() = -Phi();
      if (same && op.resolve_newton(Pt(), d, dg)) {
        Lt = Lambda + d;
        gt() = gamma() + dg;
        const double rt = residual_modes(Lt, gt(), blocks, n_blocks, Pt(), trial);
        if (rt <= 0.1 * r) {
          Lambda = Lt;
          gamma_.swap(gt_);
          Phi_.swap(Pt_);
          std::swap(now, trial);
          merit = Phi().squaredNorm();
          r = rt;
          exact = false;
          chord_ok = true;
          ++res.iterations;
          ++res.chord_steps;
          if (trace_)
            trace(SolverTraceIteration::Kind::Chord, res, r, 1.0, eps, Phi(), blocks, n_blocks, 0);
          continue;
        }
      }
    }
    // The Jacobian dPhi/dLambda = D_a + D_b G, contact by contact, on its branch of (60).
    int mode_changes = 0;
    for (int b = 0; b < n_blocks; ++b) {
      const ContactRows& k = blocks[b];
      const unsigned char mode = now[b];
      const unsigned char held = mode_[b] & kHeld;
      mode_changes += it > 0 && mode != (mode_[b] & ~kHeld);
      mode_[b] = mode | held;
      const int a = k.row;
      Eigen::Matrix3d& Da = D_a_[b];
      Eigen::Matrix3d& Db = D_b_[b];
      Da.setZero();
      Db.setZero();
      if ((mode & kNormalActive) && !held) {  // Phi_N = r_N gamma_N
        Db(0, 0) = k.r_N;
        Da(0, 0) = k.r_N * eps;
      } else {  // Phi_N = Lambda_N
        Da(0, 0) = 1.0;
      }
      if (k.nrows != 3) continue;
      if (!isotropic(k)) {
        ellipse_jacobian(k, mode, Lambda, gamma(), eps, Da, Db);
        continue;
      }
      if (mode & kStick) {  // Phi_T = r_T gamma_T
        Db.bottomRightCorner<2, 2>() = k.r_T * Eigen::Matrix2d::Identity();
        Da.bottomRightCorner<2, 2>() = k.r_T * eps * Eigen::Matrix2d::Identity();
      } else if (mode & kSlip) {  // Phi_T = Lambda_T - rho y/|y|
        const double rho = k.mu * Lambda(a);
        const Eigen::Vector2d y = Lambda.segment<2>(a + 1) - k.r_T * gamma().segment<2>(a + 1);
        const double ny = y.norm();
        const Eigen::Vector2d yh = y / ny;
        const Eigen::Matrix2d P = (rho / ny) * (Eigen::Matrix2d::Identity() - yh * yh.transpose());
        // dy/dLambda = E_T - r_T (G_T + eps E_T); drho/dLambda = mu e_N.
        Db.bottomRightCorner<2, 2>() = k.r_T * P;
        Da.bottomRightCorner<2, 2>() = (Eigen::Matrix2d::Identity() - P) + k.r_T * eps * P;
        Da.block<2, 1>(1, 0) = -k.mu * yh;
      } else {  // no friction force possible (rho <= 0): Phi_T = Lambda_T
        Da.bottomRightCorner<2, 2>().setIdentity();
      }
    }
    Pt() = -Phi();  // the right-hand side (Pt is free until the line search)
    if (!op.solve_newton(J, Pt(), d, dg)) break;
    // Armijo backtracking on |Phi|^2.
    double alpha = 1.0;
    bool accepted = false;
    for (int ls = 0; ls < 30; ++ls) {
      Lt = Lambda + alpha * d;
      gt() = gamma() + alpha * dg;
      const double rt = residual_modes(Lt, gt(), blocks, n_blocks, Pt(), trial);
      const double mt = Pt().squaredNorm();
      if (mt <= (1.0 - 1e-4 * alpha) * merit || rt <= opt.tolerance) {
        chord_ok = ls == 0 && rt <= 1e-3 * r;  // a full step, converging quadratically
        Lambda = Lt;
        gamma_.swap(gt_);
        Phi_.swap(Pt_);
        std::swap(now, trial);
        merit = mt;
        r = rt;
        exact = false;
        accepted = true;
        break;
      }
      alpha *= 0.5;
    }
    ++res.iterations;
    if (trace_)
      trace(SolverTraceIteration::Kind::Newton, res, r, accepted ? alpha : 0.0, eps, Phi(), blocks,
            n_blocks, mode_changes);
    // The hold (issue 29, docs/measurements.md): redundant resting contacts share their load
    // anywhere in G's null space, and the Newton step may have a contact that carries no force
    // (Lambda_N <= 0, on the active branch because it approaches) pull on the ground: the
    // full step then leaves the branch (Phi_N = Lambda_N < 0) and the line search fails
    // (rolling.json: alpha ~1e-4, then ~10 iterations and a Gauss-Seidel round). After a step
    // shorter than 1/100, such a contact's normal row is held at the inactive law,
    // Phi_N = Lambda_N, for the rest of the solve: the others carry the load, and if it
    // belongs on it after all, the residual (which still has its law) says so and the
    // fallback takes over as before. The answer meets the same tolerance.
    bool held_now = false;
    if (!accepted || alpha < 0.01) {
      const double rest = accepted ? 1.0 - alpha : 1.0;  // of the step, what was not taken
      for (int b = 0; b < n_blocks; ++b) {
        const int a = blocks[b].row;
        if ((mode_[b] & kNormalActive) && !(mode_[b] & kHeld) && Lambda(a) <= 0.0 &&
            Lambda(a) + rest * d(a) < 0.0) {
          mode_[b] |= kHeld;
          held_now = true;
        }
      }
    }
    if (held_now) {  // the same regularisation again, with the held rows
      chord_ok = false;
      continue;
    }
    if (accepted && alpha == 1.0) {
      eps = std::max(eps_min, 0.1 * eps);
    } else if (eps < eps_max) {
      eps = std::min(eps_max, 10.0 * eps);
      chord_ok = false;
      continue;
    }
    if (!accepted) break;
  }
  if (!exact) {
    op.gamma(Lambda, gamma());
    r = residual(Lambda, gamma(), blocks, n_blocks, Phi());
  }
  res.residual = r;
  return r <= opt.tolerance;
}

void ProxSolver::gauss_seidel(const Eigen::Ref<const Eigen::MatrixXd>& G,
                              const Eigen::Ref<const Eigen::VectorXd>& c, const ContactRows* blocks,
                              int n_blocks, Eigen::Ref<Eigen::VectorXd> Lambda, int sweeps) {
  for (int s = 0; s < sweeps && !stopped(); ++s) {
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
      if (anisotropic(k)) {  // the disk's step in the scaled variables Lambda' = S^-1 Lambda_T
        // Scales: the half by the sign of the step along t1 in the halves' mean metric.
        ContactRows mean = k;
        mean.r_T = 1.0 / std::max(k.s1 * k.s1b * G(a + 1, a + 1), k.s2 * k.s2 * G(a + 2, a + 2));
        const ContactRows h = half_rows(mean, Lambda(a + 1), g_T(0));
        const double G_s = std::max(h.s1 * h.s1 * G(a + 1, a + 1), h.s2 * h.s2 * G(a + 2, a + 2));
        const Eigen::Vector2d y(Lambda(a + 1) / h.s1 - h.s1 * g_T(0) / G_s,
                                Lambda(a + 2) / h.s2 - h.s2 * g_T(1) / G_s);
        const Eigen::Vector2d p = prox_disk(y, h.mu * Lambda(a));
        Lambda(a + 1) = h.s1 * p(0);
        Lambda(a + 2) = h.s2 * p(1);
        continue;
      }
      const Eigen::Vector2d y = Lambda.segment<2>(a + 1) - g_T / G_tt;
      Lambda.segment<2>(a + 1) = prox_disk(y, k.mu * Lambda(a));
    }
  }
}

bool ProxSolver::gauss_seidel_rounds(DelassusOperator& op, const ContactRows* blocks, int n_blocks,
                                     Eigen::Ref<Eigen::VectorXd> Lambda, const StepOptions& opt,
                                     int sweeps, SolveResult& res) {
  const Index m = op.rows();
  const int round = 50;
  while (sweeps > 0 && !stopped()) {
    const int n = std::min(round, sweeps);
    const Eigen::Ref<const Eigen::MatrixXd> G = op.dense_G();
    if (G.rows() != m) break;  // too large for a dense G (ChainDelassus::kMaxDenseRows)
    gauss_seidel(G, op.offset(), blocks, n_blocks, Lambda, n);
    sweeps -= n;
    res.iterations += n;
    if (trace_) {
      op.gamma(Lambda, gamma_.head(m));
      const double r = residual(Lambda, gamma_.head(m), blocks, n_blocks, Phi_.head(m));
      trace(SolverTraceIteration::Kind::GaussSeidel, res, r, 1.0, 0.0, Phi_.head(m), blocks,
            n_blocks, 0);
    }
    if (newton(op, blocks, n_blocks, Lambda, opt, 10, res)) return true;
  }
  return false;
}

// The proximal-point stage of the fallback (issue 29, docs/measurements.md); takes its Newton
// iterations (at most kProximalBudget) from `budget`. Where Newton and
// Gauss-Seidel both stall (rolling.json: redundant contacts at the stick boundary, G singular
// with a soft mode of eigenvalue ~1e-6 of its largest, the answer ~5e-3 N s away along it),
// each round solves the proximal subproblem: (60) with gamma = G Lambda + c + eps_p (Lambda -
// Lambda_k), centred at the last iterate Lambda_k. Its G + eps_p I is regular, so Newton
// converges on it in a few iterations; its answer is the next centre. The rounds converge to a
// solution of (60) itself (the shift vanishes at a fixed point), checked on the exact gamma
// after every round: the same tolerance. eps_p adapts: halved after a subproblem solved in
// one or two iterations (the rounds then move further), tenfold after one that did not
// converge (measured on the 22 hardest problems of rolling.json's first 0.4 s: all converged,
// 5,234 Newton iterations in all, at most 2,260).
bool ProxSolver::proximal_point(DelassusOperator& op, const ContactRows* blocks, int n_blocks,
                                Eigen::Ref<Eigen::VectorXd> Lambda, const StepOptions& opt,
                                int& budget, SolveResult& res) {
  const Index m = op.rows();
  const double scale = std::max(op.diagonal_scale(), 1e-300);
  // Not kept as views: newton() swaps these vectors' storage.
  auto gamma = [&] { return gamma_.head(m); };
  auto Phi = [&] { return Phi_.head(m); };
  double e = kProximalStart;  // eps_p / scale
  int used = 0;
  const int limit = std::min(budget, kProximalBudget);
  while (used < limit && !stopped()) {
    centre_.head(m) = Lambda;
    const int before = res.iterations;
    ProximalOperator sub(op, e * scale, centre_.head(m), D_p_.data());
    const bool ok = newton(sub, blocks, n_blocks, Lambda, opt, kProximalInner, res);
    const int it = res.iterations - before;
    used += std::max(it, 1);
    op.gamma(Lambda, gamma());
    const double r = residual(Lambda, gamma(), blocks, n_blocks, Phi());
    if (trace_)
      trace(SolverTraceIteration::Kind::ProximalPoint, res, r, ok ? 1.0 : 0.0, e * scale, Phi(),
            blocks, n_blocks, 0);
    if (r <= opt.tolerance) break;
    if (ok && it <= 2)
      e = std::max(kProximalMin, 0.5 * e);
    else if (!ok)
      e = std::min(kProximalMax, 10.0 * e);
  }
  budget -= std::min(used, budget);
  res.residual = residual(Lambda, gamma(), blocks, n_blocks, Phi());  // of (60), not the subproblem
  return res.residual <= opt.tolerance;
}

SolveResult ProxSolver::solve(DelassusOperator& op, const ContactRows* blocks, int n_blocks,
                              Eigen::Ref<Eigen::VectorXd> Lambda, Eigen::Ref<Eigen::VectorXd> gamma,
                              const StepOptions& opt) {
  SolveResult res;
  const Index m = op.rows();
  if (m == 0) {
    res.converged = true;
    return res;
  }
  reserve(static_cast<int>(std::max<Index>(m, n_blocks)));
  if (trace_) trace_->begin(op, blocks, n_blocks, Lambda);
  const bool ok = newton(op, blocks, n_blocks, Lambda, opt, opt.max_iterations, res);
  if (ok) {
    res.converged = true;
  } else {
    // Fallback, within max_fallback_iterations: rounds of projected Gauss-Seidel on the dense
    // G, each followed by a short Newton polish (most fallback steps end in the first rounds);
    // then the proximal-point stage; then the rest of the sweeps. None of it for a problem too
    // large for a dense G (ChainDelassus::kMaxDenseRows): the step returns at once.
    res.used_fallback = true;
    int budget = opt.max_fallback_iterations;
    const int first = std::min(budget, kFirstSweeps);
    budget -= first;
    res.converged = op.dense_G().rows() == m &&
                    (gauss_seidel_rounds(op, blocks, n_blocks, Lambda, opt, first, res) ||
                     proximal_point(op, blocks, n_blocks, Lambda, opt, budget, res) ||
                     gauss_seidel_rounds(op, blocks, n_blocks, Lambda, opt, budget, res));
  }
  // newton() ran last (after the last Gauss-Seidel round too), or the proximal stage, which
  // ends on the exact gamma: gamma_ is exact at Lambda and res.residual its residual.
  gamma = gamma_.head(m);
  res.converged = res.residual <= opt.tolerance;
  if (trace_) trace_->end(Lambda, gamma, res.converged);
  return res;
}

}  // namespace snake
