// A debug hook into the prox solver (engine/solver.hpp): what every Newton iteration, chord step
// and Gauss-Seidel round did, for measuring hard steps (tests and measurement tools only; no run
// sets it, and nothing of it reaches a run's output). One trace per thread.
#pragma once

#include <Eigen/Core>

#include "engine/contact_rows.hpp"
#include "engine/delassus.hpp"

namespace snake {

struct SolverTraceIteration {
  enum class Kind { Newton, Chord, GaussSeidel, ProximalPoint };
  Kind kind = Kind::Newton;
  int iteration = 0;      // the solve's iteration count after this one
  double residual = 0.0;  // max |Phi| of (60) after it [N s]
  double alpha = 0.0;     // the step length taken (0: none, the line search failed)
  double eps = 0.0;       // the proximal regularisation of the Jacobian it used [m/(N s)]
                          // (ProximalPoint: the subproblem's weight eps_p)
  int worst_block = -1;   // the contact of the largest |Phi|
  int mode_changes = 0;   // contacts whose branch of (60) differs from the previous Jacobian's
};

class SolverTrace {
 public:
  virtual ~SolverTrace() = default;
  /// A solve begins: its operator (G through it), contacts and warm start.
  virtual void begin(DelassusOperator& /*op*/, const ContactRows* /*blocks*/, int /*n_blocks*/,
                     const Eigen::Ref<const Eigen::VectorXd>& /*Lambda*/) {}
  virtual void iteration(const SolverTraceIteration& /*it*/) {}
  /// The solve ends at Lambda with gamma = G Lambda + c.
  virtual void end(const Eigen::Ref<const Eigen::VectorXd>& /*Lambda*/,
                   const Eigen::Ref<const Eigen::VectorXd>& /*gamma*/, bool /*converged*/) {}
};

/// Sets this thread's trace (null: none, the default). Returns the previous one.
SolverTrace* set_solver_trace(SolverTrace* trace);

}  // namespace snake
