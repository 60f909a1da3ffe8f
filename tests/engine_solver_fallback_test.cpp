// The Gauss-Seidel fallback of the prox solver (engine/solver.hpp), forced: with
// max_iterations = 0 Newton gives up at once, and projected Gauss-Seidel rounds on the dense G
// (each followed by a short Newton polish) must reach the same tolerance, on real contact
// problems of the paper scene (ground, obstacles). Where the answer is unique they must give
// the same answer as Newton: without friction the problem is a symmetric positive semidefinite
// LCP, whose G Lambda (so gamma and u_E = u_free + M^-1 W Lambda) is unique even though a flat
// snake's 22 normal impulses on 12 vertical freedoms are not. With Coulomb friction it is not
// unique (the friction bound mu Lambda_N follows whichever distribution of the statically
// indeterminate normal impulses the method picks; measured: end velocities 1e-4-1.7e-3 m/s
// apart, both residuals below 1e-10 N s), so there both answers are checked against the laws
// (60) themselves.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <vector>

#include "engine/contact.hpp"
#include "engine/kinematics.hpp"
#include "engine/stepper.hpp"
#include "geometry/fcl_detector.hpp"
#include "scene/scene.hpp"

namespace snake {
namespace {

TEST(SolverFallback, GaussSeidelReachesNewtonsAnswer) {
  io::SceneLoad l = io::load_scene(std::string(SNAKESIM_ASSETS) + "/scenes/paper.json");
  ASSERT_TRUE(l.ok);
  const Model& model = l.scene.model;
  const StepOptions& opt = l.scene.options.step;
  geometry::FclDetector det(contact_world(model));
  State s = initial_state(model, l.scene.start);
  Workspace ws(model);
  StepReport rep;
  int checked = 0;
  double worst_frictionless = 0.0;
  for (int k = 1; k <= 3000; ++k) {
    step(model, opt, opt.dt, &det, s, ws, rep);
    if (k % 500 != 0) continue;
    // The operator of the step just taken; both solvers see the same problem.
    const int m = ws.scratch.delassus.rows();
    const int nb = static_cast<int>(ws.out.rows.size());
    StepOptions gs = opt;
    gs.max_iterations = 0;
    for (int friction = 1; friction >= 0; --friction) {
      std::vector<ContactRows> rows(ws.out.rows.begin(), ws.out.rows.end());
      if (!friction)
        for (ContactRows& r : rows) r.mu = 0.0;
      ProxSolver newton, fallback;
      Eigen::VectorXd L_n = Eigen::VectorXd::Zero(m), L_f = Eigen::VectorXd::Zero(m);
      Eigen::VectorXd g_n(m), g_f(m), u_n, u_f, check(m), Phi(m);
      const SolveResult rn = newton.solve(ws.scratch.delassus, rows.data(), nb, L_n, g_n, opt);
      ws.scratch.delassus.velocity(L_n, u_n);
      const SolveResult rf = fallback.solve(ws.scratch.delassus, rows.data(), nb, L_f, g_f, gs);
      ws.scratch.delassus.velocity(L_f, u_f);
      const double du = (u_n - u_f).cwiseAbs().maxCoeff();
      std::printf(
          "t = %.1f s, %d contacts, %s: Newton %d iterations (residual %.1e), fallback %d "
          "(residual %.1e); |u_E difference| %.1e m/s\n",
          s.t, nb, friction ? "friction" : "frictionless", rn.iterations, rn.residual,
          rf.iterations, rf.residual, du);
      EXPECT_TRUE(rn.converged);
      EXPECT_FALSE(rn.used_fallback);
      EXPECT_TRUE(rf.used_fallback);
      EXPECT_TRUE(rf.converged) << "residual " << rf.residual;
      EXPECT_GE(rf.iterations, 50);  // at least one round of sweeps
      // Both answers against the laws (60), with gamma evaluated afresh.
      ws.scratch.delassus.gamma(L_n, check);
      EXPECT_LE(ProxSolver::residual(L_n, check, rows.data(), nb, Phi), opt.tolerance);
      ws.scratch.delassus.gamma(L_f, check);
      EXPECT_LE(ProxSolver::residual(L_f, check, rows.data(), nb, Phi), opt.tolerance);
      if (!friction) {
        worst_frictionless = std::max(worst_frictionless, du);
        // unique: residual 1e-10 N s on Phi_N = r_N gamma_N gives gamma to 5e-11 m/s
        EXPECT_LT(du, 2e-9);  // measured 1.9e-10 m/s
        EXPECT_LT((g_n - g_f).cwiseAbs().maxCoeff(), 2e-9);
      }
    }
    ++checked;
  }
  std::printf("frictionless: worst |u_E difference| %.1e m/s\n", worst_frictionless);
  EXPECT_EQ(checked, 6);
}

}  // namespace
}  // namespace snake
