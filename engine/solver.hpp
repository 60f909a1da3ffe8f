// The contact problem of one Moreau step (sections IV-B.3 and VI), after the joints have been
// eliminated:  gamma = G Lambda + c,  with G = W^T M_J^-1 W the Delassus matrix of the contact
// rows and, for every contact, the prox equations (60)
//   Lambda_N = prox_R+(Lambda_N - r_N gamma_N)
//   Lambda_T = prox_disk(mu Lambda_N)(Lambda_T - r_T gamma_T)       (if it has friction).
// Solved by a semismooth Newton method on these equations (the family of Alart and Curnier's
// modified Newton method [18]), with a tiny proximal regularisation of G in the Jacobian
// (the problem is degenerate: a flat snake has more contacts than vertical freedoms, so G is
// singular), an Armijo line search on |Phi|^2, chord steps (the factored Newton matrix again)
// once no contact changes mode and a full step converged, and projected block Gauss-Seidel
// with per-contact r = 1/G_kk as the fallback when Newton stalls (with a proximal-point stage,
// Newton on regularised subproblems, for the steps the sweeps do not settle).
// The solver sees G only through a DelassusOperator (engine/delassus.hpp): the Newton matrix
// J = D_a + D_b G is passed as its block-diagonal factors, and the operator solves with it.
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <vector>

#include "engine/contact_rows.hpp"
#include "engine/delassus.hpp"
#include "engine/options.hpp"

namespace snake {

struct SolveResult {
  bool converged = false;
  bool used_fallback = false;
  int iterations = 0;     // Newton iterations (chord steps included) + Gauss-Seidel sweeps
  int chord_steps = 0;    // of the Newton iterations, those on the last factored matrix
  double residual = 0.0;  // max |Phi| of (60) [N s]
};

class ProxSolver {
 public:
  /// Sizes the buffers for problems of up to m rows (call outside the time step).
  void reserve(int m);
  int capacity() const { return capacity_; }
  /// When set (e.g. by SIGINT), the Newton and Gauss-Seidel loops end at their next
  /// iteration: the step returns unconverged and the run loop, polling the same flag, stops.
  void set_stop_flag(const std::atomic<bool>* stop) { stop_ = stop; }

  /// Solves for Lambda (in: warm start, out: solution); `gamma` ends as G Lambda + c.
  /// blocks[k] are the rows of contact k, in row order.
  SolveResult solve(DelassusOperator& op, const ContactRows* blocks, int n_blocks,
                    Eigen::Ref<Eigen::VectorXd> Lambda, Eigen::Ref<Eigen::VectorXd> gamma,
                    const StepOptions& opt);

  /// Phi(Lambda) of (60) for given gamma; returns max |Phi|.
  static double residual(const Eigen::Ref<const Eigen::VectorXd>& Lambda,
                         const Eigen::Ref<const Eigen::VectorXd>& gamma, const ContactRows* blocks,
                         int n_blocks, Eigen::Ref<Eigen::VectorXd> Phi);

 private:
  // Newton iterations from Lambda; gamma_ ends as G Lambda + c, evaluated exactly.
  bool newton(DelassusOperator& op, const ContactRows* blocks, int n_blocks,
              Eigen::Ref<Eigen::VectorXd> Lambda, const StepOptions& opt, int max_iter,
              SolveResult& res);
  // The fallback's proximal-point stage (engine/solver.cpp): Newton iterations on proximal
  // subproblems centred at the last iterate, taken from `budget`. Returns true when (60) holds
  // to the tolerance, with gamma_ exact.
  bool proximal_point(DelassusOperator& op, const ContactRows* blocks, int n_blocks,
                      Eigen::Ref<Eigen::VectorXd> Lambda, const StepOptions& opt, int& budget,
                      SolveResult& res);
  // Rounds of projected Gauss-Seidel (`sweeps` in all), each followed by a short Newton polish.
  bool gauss_seidel_rounds(DelassusOperator& op, const ContactRows* blocks, int n_blocks,
                           Eigen::Ref<Eigen::VectorXd> Lambda, const StepOptions& opt, int sweeps,
                           SolveResult& res);
  // residual(), and each contact's branch of (60) into modes (when not null).
  static double residual_modes(const Eigen::Ref<const Eigen::VectorXd>& Lambda,
                               const Eigen::Ref<const Eigen::VectorXd>& gamma,
                               const ContactRows* blocks, int n_blocks,
                               Eigen::Ref<Eigen::VectorXd> Phi, unsigned char* modes);
  void gauss_seidel(const Eigen::Ref<const Eigen::MatrixXd>& G,
                    const Eigen::Ref<const Eigen::VectorXd>& c, const ContactRows* blocks,
                    int n_blocks, Eigen::Ref<Eigen::VectorXd> Lambda, int sweeps);

  bool stopped() const { return stop_ != nullptr && stop_->load(std::memory_order_relaxed); }

  const std::atomic<bool>* stop_ = nullptr;
  int capacity_ = 0;
  Eigen::VectorXd gamma_, Phi_, d_, dg_, Lt_, gt_, Pt_, centre_;
  std::vector<Eigen::Matrix3d> D_a_, D_b_;  // the Newton matrix's blocks, one per contact
  std::vector<Eigen::Matrix3d> D_p_;        // D_a of the proximal subproblem (proximal_point)
  std::vector<unsigned char> mode_;  // per contact, the mode the factored Newton matrix is at
  std::vector<unsigned char> mode_now_, mode_trial_;  // per contact, at the current / trial point
};

}  // namespace snake
