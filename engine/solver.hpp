// The contact problem of one Moreau step (sections IV-B.3 and VI), after the joints have been
// eliminated:  gamma = G Lambda + c,  with G = W^T M_J^-1 W the Delassus matrix of the contact
// rows and, for every contact, the prox equations (60)
//   Lambda_N = prox_R+(Lambda_N - r_N gamma_N)
//   Lambda_T = prox_disk(mu Lambda_N)(Lambda_T - r_T gamma_T)       (if it has friction).
// Solved by a semismooth Newton method on these equations (the family of Alart and Curnier's
// modified Newton method [18]), with a tiny proximal regularisation of G in the Jacobian
// (the problem is degenerate: a flat snake has more contacts than vertical freedoms, so G is
// singular), an Armijo line search on |Phi|^2, and projected block Gauss-Seidel with per-contact
// r = 1/G_kk as the fallback when Newton stalls.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "engine/options.hpp"

namespace snake {

/// One contact's rows in Lambda and gamma: the normal at `row`, the two tangents after it.
struct ContactRows {
  int row = 0;       // first row
  int nrows = 1;     // 1 (normal only) or 3 (normal + 2 tangents)
  double mu = 0.0;   // friction coefficient [-]
  double r_N = 2.0;  // prox parameter of the normal law
  double r_T = 0.5;  // prox parameter of the friction law
};

struct SolveResult {
  bool converged = false;
  bool used_fallback = false;
  int iterations = 0;     // Newton iterations + Gauss-Seidel sweeps
  double residual = 0.0;  // max |Phi| of (60) [N s]
};

class ProxSolver {
 public:
  /// Sizes the buffers for problems of up to m rows (call outside the time step).
  void reserve(int m);
  int capacity() const { return capacity_; }

  /// Solves for Lambda (in: warm start, out: solution). G is m x m, c has m rows.
  SolveResult solve(const Eigen::Ref<const Eigen::MatrixXd>& G,
                    const Eigen::Ref<const Eigen::VectorXd>& c, const ContactRows* blocks,
                    int n_blocks, Eigen::Ref<Eigen::VectorXd> Lambda, const Options& opt);

  /// Phi(Lambda) of (60) for gamma = G Lambda + c; returns max |Phi|.
  static double residual(const Eigen::Ref<const Eigen::VectorXd>& Lambda,
                         const Eigen::Ref<const Eigen::VectorXd>& gamma, const ContactRows* blocks,
                         int n_blocks, Eigen::Ref<Eigen::VectorXd> Phi);

 private:
  bool newton(const Eigen::Ref<const Eigen::MatrixXd>& G, const Eigen::Ref<const Eigen::VectorXd>& c,
              const ContactRows* blocks, int n_blocks, Eigen::Ref<Eigen::VectorXd> Lambda,
              const Options& opt, int max_iter, SolveResult& res);
  void gauss_seidel(const Eigen::Ref<const Eigen::MatrixXd>& G,
                    const Eigen::Ref<const Eigen::VectorXd>& c, const ContactRows* blocks,
                    int n_blocks, Eigen::Ref<Eigen::VectorXd> Lambda, int sweeps);

  int capacity_ = 0;
  Eigen::MatrixXd J_;  // Newton Jacobian, capacity x capacity (top-left m x m used)
  Eigen::VectorXd gamma_, Phi_, d_, Lt_, gt_, Pt_;
  std::vector<int> piv_;
};

}  // namespace snake
