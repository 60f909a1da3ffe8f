// The rolling gait's hard steps (issue 29): assets/scenes/rolling.json, friction at the contact
// point, on redundant resting contacts. The solver's trace (engine/solver_trace.hpp) records every
// Newton iteration; with SNAKESIM_SOLVER_TRACE=1 in the environment the test prints the residual
// per iteration of every step that took more than 8 iterations or the fallback, with what the
// contacts were doing and the spectrum of G (docs/measurements.md has the measurement).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "engine/delassus.hpp"
#include "engine/kinematics.hpp"
#include "engine/solver.hpp"
#include "engine/solver_trace.hpp"
#include "engine/stepper.hpp"
#include "scene/scene.hpp"

namespace snake {
namespace {

struct Recorder final : SolverTrace {
  std::vector<SolverTraceIteration> its;
  std::vector<ContactRows> rows;
  Eigen::MatrixXd G;
  Eigen::VectorXd c, Lambda0;
  double scale = 0.0;
  bool keep_problem = false;
  void begin(DelassusOperator& op, const ContactRows* blocks, int n_blocks,
             const Eigen::Ref<const Eigen::VectorXd>& Lambda) override {
    its.clear();
    kept = false;
    rows.assign(blocks, blocks + n_blocks);
    Lambda0 = Lambda;
    scale = op.diagonal_scale();
    if (keep_problem) {
      G = op.dense_G();
      c = op.offset();
    }
  }
  // Each problem that reached the fallback while keep_problem was on, once.
  struct Problem {
    std::vector<ContactRows> rows;
    Eigen::MatrixXd G;
    Eigen::VectorXd c, Lambda0;
    double scale = 0.0;
  };
  std::vector<Problem> hard;
  bool kept = false;  // this solve's problem is in `hard`
  void iteration(const SolverTraceIteration& it) override {
    its.push_back(it);
    if (keep_problem && it.kind == SolverTraceIteration::Kind::GaussSeidel && !kept) {
      hard.push_back(Problem{rows, G, c, Lambda0, scale});
      kept = true;
    }
  }
};

// A dense G with the chain operator's diagonal scale (the solver's regularisation follows it),
// so that the solver takes the path it took in the step.
class ScaledDense final : public DelassusOperator {
 public:
  ScaledDense(const Eigen::MatrixXd& G, const Eigen::VectorXd& c, double scale)
      : dense_(G, c), scale_(scale) {}
  int rows() const override { return dense_.rows(); }
  void gamma(const Eigen::Ref<const Eigen::VectorXd>& Lambda,
             Eigen::Ref<Eigen::VectorXd> gamma) override {
    dense_.gamma(Lambda, gamma);
  }
  bool solve_newton(const NewtonBlocks& J, const Eigen::Ref<const Eigen::VectorXd>& rhs,
                    Eigen::Ref<Eigen::VectorXd> d, Eigen::Ref<Eigen::VectorXd> dgamma) override {
    return dense_.solve_newton(J, rhs, d, dgamma);
  }
  bool resolve_newton(const Eigen::Ref<const Eigen::VectorXd>& rhs, Eigen::Ref<Eigen::VectorXd> d,
                      Eigen::Ref<Eigen::VectorXd> dgamma) override {
    return dense_.resolve_newton(rhs, d, dgamma);
  }
  double diagonal_scale() const override { return scale_; }
  Eigen::Ref<const Eigen::MatrixXd> dense_G() override { return dense_.dense_G(); }
  Eigen::Ref<const Eigen::VectorXd> offset() const override { return dense_.offset(); }

 private:
  DenseDelassus dense_;
  double scale_;
};

struct Totals {
  long steps = 0, unconverged = 0, fallback = 0, iterations = 0;
  double worst = 0.0;
};

// rolling.json from its start, stepped without a detector (the ground plane only).
struct RollingScene {
  io::SceneLoad l = io::load_scene(std::string(SNAKESIM_ASSETS) + "/scenes/rolling.json");
  const Model& model = l.scene.model;
  const StepOptions& opt = l.scene.options.step;
  State s = initial_state(model, l.scene.start);
  Workspace ws{model};
  StepReport rep;
  void step_once() { step(model, opt, opt.dt, nullptr, s, ws, rep); }
};

Totals run_rolling(double duration, bool print) {
  RollingScene sc;
  EXPECT_TRUE(sc.l.ok);
  const StepOptions& opt = sc.opt;
  const State& s = sc.s;
  const Workspace& ws = sc.ws;
  const StepReport& rep = sc.rep;
  Recorder rec;
  rec.keep_problem = print;
  SolverTrace* old = set_solver_trace(&rec);
  Totals t;
  std::vector<int> per_second(static_cast<std::size_t>(duration) + 1, 0);
  const long n = static_cast<long>(duration / opt.dt + 0.5);
  for (long k = 0; k < n; ++k) {
    const double t0 = s.t;
    sc.step_once();
    ++t.steps;
    t.unconverged += !rep.converged;
    t.fallback += rep.used_fallback;
    if (rep.used_fallback) ++per_second[static_cast<std::size_t>(t0)];
    if (!rep.converged)
      std::printf("unconverged: the step from t = %.3f s, residual %.1e N s\n", t0, rep.residual);
    t.iterations += rep.iterations;
    t.worst = std::max(t.worst, rep.residual);
    if (!print || (rep.iterations <= 8 && !rep.used_fallback)) continue;
    // The last solve's problem (with predictive re-checks, the last round's).
    std::printf("step %ld t %.3f: %d iterations%s%s, %zu contacts, residual %.2e\n", k, t0,
                rep.iterations, rep.used_fallback ? ", fallback" : "",
                rep.converged ? "" : ", UNCONVERGED", rec.rows.size(), rep.residual);
    for (const SolverTraceIteration& it : rec.its)
      std::printf("  %c %3d r %.3e alpha %.3g eps %.1e worst %d changes %d\n",
                  it.kind == SolverTraceIteration::Kind::Newton          ? 'N'
                  : it.kind == SolverTraceIteration::Kind::Chord         ? 'C'
                  : it.kind == SolverTraceIteration::Kind::ProximalPoint ? 'P'
                                                                         : 'G',
                  it.iteration, it.residual, it.alpha, it.eps, it.worst_block, it.mode_changes);
    // The contacts: link, gap, and the normal rows' Delassus spectrum.
    const int nb = static_cast<int>(rec.rows.size());
    std::vector<int> nrm;
    for (int b = 0; b < nb; ++b) nrm.push_back(rec.rows[b].row);
    Eigen::MatrixXd GN(nb, nb);
    for (int i = 0; i < nb; ++i)
      for (int j = 0; j < nb; ++j) GN(i, j) = rec.G(nrm[i], nrm[j]);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(GN);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ef(rec.G);
    std::printf(
        "  G_NN eigenvalues: min %.2e max %.2e, below 1e-6 max: %ld of %d; full G min %.2e"
        " max %.2e, below 1e-6 max: %ld of %ld\n",
        es.eigenvalues()(0), es.eigenvalues()(nb - 1),
        (es.eigenvalues().array() < 1e-6 * es.eigenvalues()(nb - 1)).count(), nb,
        ef.eigenvalues()(0), ef.eigenvalues()(rec.G.rows() - 1),
        (ef.eigenvalues().array() < 1e-6 * ef.eigenvalues()(rec.G.rows() - 1)).count(),
        static_cast<long>(rec.G.rows()));
    for (int b = 0; b < nb; ++b) {
      const ContactPoint& cp = ws.out.active[b];
      const int a = rec.rows[b].row;
      std::printf(
          "  contact %2d link %2d key %d g %+.2e L0 (%+.3e %+.3e %+.3e) L (%+.3e %+.3e "
          "%+.3e) gamma (%+.2e %+.2e %+.2e) c_N %+.2e\n",
          b, cp.link, static_cast<int>(contact_key(cp)), cp.g, rec.Lambda0(a), rec.Lambda0(a + 1),
          rec.Lambda0(a + 2), ws.out.Lambda(a), ws.out.Lambda(a + 1), ws.out.Lambda(a + 2),
          ws.out.gamma(a), ws.out.gamma(a + 1), ws.out.gamma(a + 2), rec.c(a));
    }
  }
  set_solver_trace(old);
  std::printf("fallback steps per second:");
  for (int f : per_second) std::printf(" %d", f);
  std::printf("\n");
  std::printf(
      "rolling.json %.2f s: %ld steps, %ld unconverged, %ld on the fallback, %.3f "
      "iterations a step, worst residual %.1e N s\n",
      duration, t.steps, t.unconverged, t.fallback,
      static_cast<double>(t.iterations) / static_cast<double>(t.steps), t.worst);
  return t;
}

// 20 s of rolling.json. Before the hold of zero-force contacts (engine/solver.cpp, issue 29):
// 11 unconverged steps, 1,923 on the fallback, 12.5 iterations a step; with it 5, 56 and 4.85,
// the unconverged steps all in the first 0.25 s (redundant contacts at the stick boundary, G
// singular with a soft mode; docs/measurements.md); with the fallback's proximal-point stage
// 0, 53 and 3.26. Bounds: a margin over what the code achieves (the hard steps are chaotic).
TEST(RollingStall, TwentySecondsOnFewIterations) {
  const char* env = std::getenv("SNAKESIM_SOLVER_TRACE");
  const Totals t = run_rolling(20.0, env != nullptr && env[0] == '1');
  EXPECT_EQ(t.steps, 20000);
  EXPECT_EQ(t.unconverged, 0);
  EXPECT_LE(t.worst, 1e-10);  // the scene's tolerance
  EXPECT_LE(t.fallback, 80);
  EXPECT_LE(static_cast<double>(t.iterations) / static_cast<double>(t.steps), 4.0);
}

// The first 0.5 s, where the 5 unconverged steps were (t = 0.131-0.245 s; worst residual
// 1.1e-7 N s) before the proximal-point stage.
TEST(RollingConverges, FirstHalfSecond) {
  const Totals t = run_rolling(0.5, false);
  EXPECT_EQ(t.steps, 500);
  EXPECT_EQ(t.unconverged, 0);
  EXPECT_LE(t.worst, 1e-10);
  EXPECT_LE(t.fallback, 25);                                                          // measured 14
  EXPECT_LE(static_cast<double>(t.iterations) / static_cast<double>(t.steps), 40.0);  // 27.6
}

// The hardest problem of the first 0.25 s, solved again on its own from the same warm start with
// a dense G: of the problems that reached the fallback there, the one that 500 Gauss-Seidel
// sweeps (each round polished by Newton) leave farthest from the tolerance. They stall (residual
// above 1e-9 N s); the proximal-point stage solves it to the tolerance, checked on gamma
// evaluated afresh. (On today's trajectory the step from t = 0.131 s; picked by search, so that
// a change of the trajectory does not lose the test its problem.)
TEST(RollingConverges, ProximalPointSolvesWhereGaussSeidelStalls) {
  RollingScene sc;
  ASSERT_TRUE(sc.l.ok);
  const StepOptions& opt = sc.opt;
  Recorder rec;
  rec.keep_problem = true;
  SolverTrace* old = set_solver_trace(&rec);
  for (int k = 0; k < 250; ++k) sc.step_once();
  set_solver_trace(old);
  ASSERT_FALSE(rec.hard.empty());
  ProxSolver solver;
  StepOptions gs = opt;
  gs.max_fallback_iterations = 500;  // Gauss-Seidel rounds only: no budget for the proximal stage
  auto solve = [&](const Recorder::Problem& p, const StepOptions& o, Eigen::VectorXd& Lambda,
                   Eigen::VectorXd& gamma) {
    ScaledDense op(p.G, p.c, p.scale);
    Lambda = p.Lambda0;
    gamma.resize(p.c.size());
    return solver.solve(op, p.rows.data(), static_cast<int>(p.rows.size()), Lambda, gamma, o);
  };
  std::size_t worst = 0;
  double worst_gs = 0.0;
  SolveResult r_gs;
  Eigen::VectorXd Lambda, gamma;
  for (std::size_t i = 0; i < rec.hard.size(); ++i) {
    const SolveResult r = solve(rec.hard[i], gs, Lambda, gamma);
    if (r.residual > worst_gs) {
      worst_gs = r.residual;
      worst = i;
      r_gs = r;
    }
  }
  const Recorder::Problem& p = rec.hard[worst];
  const int m = static_cast<int>(p.c.size());
  const int nb = static_cast<int>(p.rows.size());
  ASSERT_EQ(m, 3 * nb);
  std::printf(
      "%zu problems on the fallback; the hardest: Gauss-Seidel rounds %d iterations, "
      "residual %.2e N s\n",
      rec.hard.size(), r_gs.iterations, r_gs.residual);
  EXPECT_TRUE(r_gs.used_fallback);
  EXPECT_FALSE(r_gs.converged);
  EXPECT_GT(r_gs.residual, 1e-9);
  const SolveResult r = solve(p, opt, Lambda, gamma);
  std::printf("with the proximal stage: %d iterations, residual %.2e N s\n", r.iterations,
              r.residual);
  EXPECT_TRUE(r.used_fallback);
  EXPECT_TRUE(r.converged);
  Eigen::VectorXd check(m), Phi(m);
  ScaledDense op(p.G, p.c, p.scale);
  op.gamma(Lambda, check);
  EXPECT_LE((check - gamma).cwiseAbs().maxCoeff(), 1e-15);
  EXPECT_LE(ProxSolver::residual(Lambda, check, p.rows.data(), nb, Phi), opt.tolerance);
  EXPECT_LE(r.iterations, 2000);  // measured 723
}

}  // namespace
}  // namespace snake
