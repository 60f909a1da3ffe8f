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

#include "engine/kinematics.hpp"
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
  bool keep_problem = false;
  void begin(DelassusOperator& op, const ContactRows* blocks, int n_blocks,
             const Eigen::Ref<const Eigen::VectorXd>& Lambda) override {
    its.clear();
    rows.assign(blocks, blocks + n_blocks);
    Lambda0 = Lambda;
    if (keep_problem) {
      G = op.dense_G();
      c = op.offset();
    }
  }
  void iteration(const SolverTraceIteration& it) override { its.push_back(it); }
};

struct Totals {
  long steps = 0, unconverged = 0, fallback = 0, iterations = 0;
  double worst = 0.0;
};

Totals run_rolling(double duration, bool print) {
  io::SceneLoad l = io::load_scene(std::string(SNAKESIM_ASSETS) + "/scenes/rolling.json");
  EXPECT_TRUE(l.ok);
  const Model& model = l.scene.model;
  const StepOptions& opt = l.scene.options.step;
  State s = initial_state(model, l.scene.start);
  Workspace ws(model);
  StepReport rep;
  Recorder rec;
  rec.keep_problem = print;
  SolverTrace* old = set_solver_trace(&rec);
  Totals t;
  std::vector<int> per_second(static_cast<std::size_t>(duration) + 1, 0);
  const long n = static_cast<long>(duration / opt.dt + 0.5);
  for (long k = 0; k < n; ++k) {
    const double t0 = s.t;
    step(model, opt, opt.dt, nullptr, s, ws, rep);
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
                  it.kind == SolverTraceIteration::Kind::Newton  ? 'N'
                  : it.kind == SolverTraceIteration::Kind::Chord ? 'C'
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
// 11 unconverged steps, 1,923 on the fallback, 12.5 iterations a step; with it 5, 56 and 4.85
// (the hard steps are chaotic: a change of rounding elsewhere gave 9, 62 and 6.4). The
// unconverged steps are all in the first 0.25 s, redundant contacts sliding at the stick
// boundary (docs/measurements.md). Bounds: a margin over what the code achieves.
TEST(RollingStall, TwentySecondsOnFewIterations) {
  const char* env = std::getenv("SNAKESIM_SOLVER_TRACE");
  const Totals t = run_rolling(20.0, env != nullptr && env[0] == '1');
  EXPECT_EQ(t.steps, 20000);
  EXPECT_LE(t.unconverged, 10);
  EXPECT_LE(t.fallback, 150);
  EXPECT_LE(static_cast<double>(t.iterations) / static_cast<double>(t.steps), 8.0);
}

}  // namespace
}  // namespace snake
