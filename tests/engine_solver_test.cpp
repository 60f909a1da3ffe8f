// ProxSolver (engine/solver.cpp) on its own: small Delassus problems given densely
// (DenseDelassus) whose solution is known in closed form.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <vector>

#include "engine/delassus.hpp"
#include "engine/options.hpp"
#include "engine/solver.hpp"

namespace snake {
namespace {

struct Problem {
  Eigen::MatrixXd G;
  Eigen::VectorXd c;
  std::vector<ContactRows> rows;
};

SolveResult solve(const Problem& p, Eigen::VectorXd& Lambda, Eigen::VectorXd& gamma) {
  DenseDelassus op(p.G, p.c);
  ProxSolver solver;
  solver.reserve(static_cast<int>(p.c.size()));
  Lambda = Eigen::VectorXd::Zero(p.c.size());
  gamma = Eigen::VectorXd::Zero(p.c.size());
  return solver.solve(op, p.rows.data(), static_cast<int>(p.rows.size()), Lambda, gamma,
                      StepOptions{});
}

ContactRows normal_row(int row) {
  ContactRows r;
  r.row = row;
  r.nrows = 1;
  return r;
}

ContactRows friction_rows(int row, double mu) {
  ContactRows r;
  r.row = row;
  r.nrows = 3;
  r.mu = mu;
  return r;
}

// One frictionless contact: approaching (c < 0) it takes Lambda = -c / g and stops (gamma = 0);
// separating it takes nothing.
TEST(EngineSolver, OneNormalContact) {
  Problem p{
      Eigen::MatrixXd::Constant(1, 1, 0.5), Eigen::VectorXd::Constant(1, -2.0), {normal_row(0)}};
  Eigen::VectorXd Lambda, gamma;
  SolveResult r = solve(p, Lambda, gamma);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(Lambda(0), 4.0, 1e-12);
  EXPECT_NEAR(gamma(0), 0.0, 1e-12);
  EXPECT_LE(r.residual, StepOptions{}.tolerance);

  p.c(0) = 1.5;
  r = solve(p, Lambda, gamma);
  ASSERT_TRUE(r.converged);
  EXPECT_EQ(Lambda(0), 0.0);
  EXPECT_NEAR(gamma(0), 1.5, 1e-12);
}

// Two coupled frictionless contacts, G = [2 1; 1 2]: both pushing in, both active,
// Lambda = G^-1 (-c); one separating, it stays open and the other carries alone.
TEST(EngineSolver, TwoCoupledContactsComplementarity) {
  Problem p;
  p.G.resize(2, 2);
  p.G << 2.0, 1.0, 1.0, 2.0;
  p.c = Eigen::Vector2d(-1.0, -1.0);
  p.rows = {normal_row(0), normal_row(1)};
  Eigen::VectorXd Lambda, gamma;
  ASSERT_TRUE(solve(p, Lambda, gamma).converged);
  EXPECT_NEAR(Lambda(0), 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(Lambda(1), 1.0 / 3.0, 1e-12);
  EXPECT_NEAR(gamma.norm(), 0.0, 1e-12);

  p.c = Eigen::Vector2d(-1.0, 1.0);  // contact 1 separates: Lambda_1 = 0, Lambda_0 = 1/2
  ASSERT_TRUE(solve(p, Lambda, gamma).converged);
  EXPECT_NEAR(Lambda(0), 0.5, 1e-12);
  EXPECT_EQ(Lambda(1), 0.0);
  EXPECT_NEAR(gamma(0), 0.0, 1e-12);
  EXPECT_NEAR(gamma(1), 1.5, 1e-12);
}

// One contact with Coulomb friction and G = diag(a, b, b): the normal impulse is -c_N / a;
// a small tangential velocity is stopped (stick, Lambda_T = -c_T / b inside the disk), a
// large one is only slowed (slip, Lambda_T = -mu Lambda_N c_T / |c_T| on the disk's edge).
TEST(EngineSolver, CoulombStickAndSlip) {
  const double a = 2.0, b = 4.0, mu = 0.5;
  Problem p;
  p.G = Eigen::Vector3d(a, b, b).asDiagonal();
  p.rows = {friction_rows(0, mu)};
  Eigen::VectorXd Lambda, gamma;

  p.c = Eigen::Vector3d(-2.0, 0.3, -0.4);  // Lambda_N = 1; stick needs |c_T| / b <= mu: 0.125
  ASSERT_TRUE(solve(p, Lambda, gamma).converged);
  EXPECT_NEAR(Lambda(0), 1.0, 1e-12);
  EXPECT_NEAR(Lambda(1), -0.3 / b, 1e-12);
  EXPECT_NEAR(Lambda(2), 0.4 / b, 1e-12);
  EXPECT_NEAR(gamma.norm(), 0.0, 1e-12);

  p.c = Eigen::Vector3d(-2.0, 3.0, -4.0);  // |c_T| = 5: slip, |Lambda_T| = mu Lambda_N = 0.5
  ASSERT_TRUE(solve(p, Lambda, gamma).converged);
  EXPECT_NEAR(Lambda(0), 1.0, 1e-12);
  EXPECT_NEAR(Lambda(1), -0.5 * 3.0 / 5.0, 1e-12);
  EXPECT_NEAR(Lambda(2), 0.5 * 4.0 / 5.0, 1e-12);
  EXPECT_NEAR(gamma(0), 0.0, 1e-12);
  // The sliding velocity keeps the direction of c_T, reduced by b |Lambda_T|.
  EXPECT_NEAR(gamma(1), 3.0 * (1.0 - b * 0.5 / 5.0), 1e-12);
  EXPECT_NEAR(gamma(2), -4.0 * (1.0 - b * 0.5 / 5.0), 1e-12);
}

// residual() is zero at the solution and max |Phi| away from it.
TEST(EngineSolver, ResidualOfTheProxEquations) {
  const std::vector<ContactRows> rows = {normal_row(0)};
  Eigen::VectorXd Phi(1);
  // Lambda = 1, gamma = 0: Lambda = prox(Lambda - r gamma) holds.
  EXPECT_EQ(
      ProxSolver::residual(Eigen::VectorXd::Ones(1), Eigen::VectorXd::Zero(1), rows.data(), 1, Phi),
      0.0);
  // Lambda = 1 while separating fast: prox(1 - r_N * 10) = 0, |Phi| = 1.
  EXPECT_NEAR(ProxSolver::residual(Eigen::VectorXd::Ones(1), Eigen::VectorXd::Constant(1, 10.0),
                                   rows.data(), 1, Phi),
              1.0, 1e-12);
}

}  // namespace
}  // namespace snake
