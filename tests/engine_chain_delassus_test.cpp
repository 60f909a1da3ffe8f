// The O(n) chain operator against brute-force dense linear algebra: gamma = G Lambda + c,
// the dense G of the fallback, the end velocities, and the Newton direction of
// (D_a + D_b G) d = rhs, on random chains with random contacts (frictionless ones too, and
// links with none, several, and contacts listed out of link order).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <random>

#include "engine/chain_delassus.hpp"
#include "engine/dynamics.hpp"
#include "engine/joint_damping.hpp"
#include "engine/joint_system.hpp"
#include "engine_test_util.hpp"

namespace snake {
namespace {

struct Problem {
  Model model;
  std::vector<LinkPose> P;
  JointSystem joints;
  std::vector<ContactPoint> contacts;
  std::vector<ForceDirections> W_c;  // their force directions (random)
  std::vector<ContactRows> rows;
  Eigen::VectorXd u_free;
  int m = 0;
  // brute force
  Eigen::MatrixXd W, MJinv, G;
  Eigen::VectorXd c;
};

double max_abs(const Eigen::MatrixXd& v) { return v.size() > 0 ? v.cwiseAbs().maxCoeff() : 0.0; }

Vec6 random_vec6(std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Vec6 v;
  for (int k = 0; k < 6; ++k) v(k) = U(rng);
  return v;
}

// link0_contacts: that many more contacts on link 0 (5 or 6 take the elimination's
// runtime-size kernel, like a link on the ground beside a box).
Problem make_problem(int n, unsigned seed, int per_pass = 1, int link0_contacts = 0) {
  std::mt19937 rng(seed);
  Problem p;
  p.model.n = n;
  if (seed % 2 == 0) {  // even seeds: per-link bodies (masses and inertias 0.5x to 4x the paper's)
    std::uniform_real_distribution<double> F(0.5, 4.0);
    for (int i = 0; i < n; ++i) {
      LinkBody b;
      b.L *= F(rng);
      b.m *= F(rng);
      b.Theta1 *= F(rng);
      b.Theta3 *= F(rng);
      p.model.bodies.push_back(b);
    }
  }
  const State s = test::random_state(p.model, rng);
  p.P.resize(n);
  link_poses(p.model, s.q, p.P.data());
  p.joints.resize(p.model);
  p.joints.factor(p.model, p.P.data());
  // Contacts: 0..2 per_pass per link, two passes (like ground first, then obstacles), random mu.
  std::uniform_int_distribution<int> count(0, per_pass);
  std::bernoulli_distribution frictionless(0.25);
  for (int pass = 0; pass < 2; ++pass)
    for (int i = 0; i < n; ++i)
      for (int k = count(rng) + (pass == 0 && i == 0 ? link0_contacts : 0); k > 0; --k) {
        ContactPoint cp;
        cp.link = i;
        ForceDirections W;
        W.w_N = random_vec6(rng);
        W.w_T1 = random_vec6(rng);
        W.w_T2 = random_vec6(rng);
        cp.mu = frictionless(rng) ? 0.0 : 0.4;
        ContactRows r;
        r.row = p.m;
        r.mu = cp.mu;
        r.nrows = cp.mu > 0.0 ? 3 : 1;
        p.m += r.nrows;
        p.contacts.push_back(cp);
        p.W_c.push_back(W);
        p.rows.push_back(r);
      }
  p.u_free = Eigen::VectorXd::Zero(6 * n);
  for (int i = 0; i < n; ++i) p.u_free.segment<6>(6 * i) = random_vec6(rng);
  Eigen::VectorXd rhs(4 * (n - 1)), lam(4 * (n - 1));
  p.joints.remove_violation(p.u_free, rhs, lam);

  // Brute force: M_J^-1 = M^-1 - M^-1 W_J (W_J^T M^-1 W_J)^-1 W_J^T M^-1 with dense matrices.
  Eigen::MatrixXd Minv = Eigen::MatrixXd::Zero(6 * n, 6 * n);
  for (int i = 0; i < n; ++i)
    Minv.block<6, 6>(6 * i, 6 * i) = inverse_mass_diagonal(p.model, i).asDiagonal();
  Eigen::MatrixXd WJ = Eigen::MatrixXd::Zero(6 * n, 4 * (n - 1));
  for (int j = 0; j < n - 1; ++j) WJ.block<12, 4>(6 * j, 4 * j) = p.joints.W_J[j];
  const Eigen::MatrixXd A = WJ.transpose() * Minv * WJ;
  p.MJinv = Minv - Minv * WJ * A.ldlt().solve(WJ.transpose() * Minv);
  p.W = Eigen::MatrixXd::Zero(6 * n, p.m);
  for (std::size_t k = 0; k < p.contacts.size(); ++k) {
    const ContactPoint& cp = p.contacts[k];
    const Vec6* w[3] = {&p.W_c[k].w_N, &p.W_c[k].w_T1, &p.W_c[k].w_T2};
    for (int j = 0; j < p.rows[k].nrows; ++j)
      p.W.block<6, 1>(6 * cp.link, p.rows[k].row + j) = *w[j];
  }
  p.G = p.W.transpose() * p.MJinv * p.W;
  p.c = p.W.transpose() * p.u_free;
  return p;
}

class ChainDelassusTest : public ::testing::TestWithParam<int> {};

TEST_P(ChainDelassusTest, GammaVelocityAndDenseGMatchBruteForce) {
  const int n = GetParam();
  for (unsigned seed = 1; seed <= 5; ++seed) {
    Problem p = make_problem(n, seed);
    ChainDelassus chain;
    chain.reserve(p.model, 4, 4);  // deliberately small: setup must grow the buffers
    chain.setup(p.joints, p.contacts.data(), p.W_c.data(), p.rows.data(),
                static_cast<int>(p.contacts.size()), p.u_free);
    ASSERT_EQ(chain.rows(), p.m);
    std::mt19937 rng(100 + seed);
    std::normal_distribution<double> N(0.0, 1.0);
    Eigen::VectorXd Lambda(p.m);
    for (int k = 0; k < p.m; ++k) Lambda(k) = N(rng);

    Eigen::VectorXd gamma(p.m);
    chain.gamma(Lambda, gamma);
    const Eigen::VectorXd gamma_ref = p.G * Lambda + p.c;
    EXPECT_LT(max_abs(gamma - gamma_ref), 1e-11 * (1.0 + max_abs(gamma_ref)))
        << "n " << n << " seed " << seed;

    Eigen::VectorXd u;
    chain.velocity(Lambda, u);
    EXPECT_LT(max_abs(u - (p.u_free + p.MJinv * p.W * Lambda)), 1e-11);
    Eigen::VectorXd gJ(4 * (n - 1));
    p.joints.velocities(u, gJ);
    EXPECT_LT(max_abs(gJ), 1e-11);  // gamma_J = W_J^T u_E = 0

    const Eigen::MatrixXd G = chain.dense_G();
    EXPECT_LT(max_abs(G - p.G), 1e-12) << "n " << n << " seed " << seed;
    EXPECT_LT(max_abs(chain.offset() - p.c), 1e-12);
  }
}

// Newton blocks like the solver's: normal rows either Lambda_N (D_a = 1) or r gamma_N
// (D_b = r, D_a = r eps), tangent rows stick, slip (coupled to the normal) or zero.
struct Blocks {
  std::vector<Eigen::Matrix3d> D_a, D_b;
  Eigen::MatrixXd Jm;  // D_a + D_b G, dense
};

// Each contact's branch: normal 0 Lambda_N, 1 r gamma_N; tangent 0 zero (no friction force),
// 1 stick, 2 slip. `normal` and `tangent` give them contact by contact (tangent only for a
// contact with friction), in that order.
template <class Normal, class Tangent>
Blocks blocks_on(const Problem& p, std::mt19937& rng, Normal&& normal, Tangent&& tangent) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const int nb = static_cast<int>(p.rows.size());
  Blocks B{std::vector<Eigen::Matrix3d>(nb, Eigen::Matrix3d::Zero()),
           std::vector<Eigen::Matrix3d>(nb, Eigen::Matrix3d::Zero()),
           Eigen::MatrixXd::Zero(p.m, p.m)};
  const double eps = 1e-6;
  for (int k = 0; k < nb; ++k) {
    if (normal() == 0) {
      B.D_a[k](0, 0) = 1.0;
    } else {
      B.D_b[k](0, 0) = 2.0;
      B.D_a[k](0, 0) = 2.0 * eps;
    }
    if (p.rows[k].nrows == 1) continue;
    const int t = tangent();
    if (t == 0) {
      B.D_a[k].bottomRightCorner<2, 2>().setIdentity();
    } else if (t == 1) {
      B.D_b[k].bottomRightCorner<2, 2>() = 0.5 * Eigen::Matrix2d::Identity();
      B.D_a[k].bottomRightCorner<2, 2>() = 0.5 * eps * Eigen::Matrix2d::Identity();
    } else {
      const Eigen::Vector2d yh = Eigen::Vector2d(U(rng), U(rng)).normalized();
      const Eigen::Matrix2d P = 0.7 * (Eigen::Matrix2d::Identity() - yh * yh.transpose());
      B.D_b[k].bottomRightCorner<2, 2>() = 0.5 * P;
      B.D_a[k].bottomRightCorner<2, 2>() = Eigen::Matrix2d::Identity() - P + 0.5 * eps * P;
      B.D_a[k].block<2, 1>(1, 0) = -0.4 * yh;
    }
  }
  for (int k = 0; k < nb; ++k) {
    const int a = p.rows[k].row, nr = p.rows[k].nrows;
    B.Jm.middleRows(a, nr) = B.D_b[k].topLeftCorner(nr, nr) * p.G.middleRows(a, nr);
    B.Jm.block(a, a, nr, nr) += B.D_a[k].topLeftCorner(nr, nr);
  }
  return B;
}

Blocks random_blocks(const Problem& p, std::mt19937& rng) {
  std::uniform_int_distribution<int> mode(0, 2);
  return blocks_on(
      p, rng, [&] { return mode(rng) == 0 ? 0 : 1; }, [&] { return mode(rng); });
}

Eigen::VectorXd random_rhs(int m, std::mt19937& rng) {
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Eigen::VectorXd rhs(m);
  for (int k = 0; k < m; ++k) rhs(k) = U(rng);
  return rhs;
}

// The chain operator on p's problem (buffers for up to 64 contacts and 256 rows).
void set_up(ChainDelassus& chain, const Problem& p) {
  chain.reserve(p.model, 64, 256);
  chain.setup(p.joints, p.contacts.data(), p.W_c.data(), p.rows.data(),
              static_cast<int>(p.contacts.size()), p.u_free);
}

TEST_P(ChainDelassusTest, NewtonDirectionMatchesDenseLu) {
  const int n = GetParam();
  for (unsigned seed = 1; seed <= 5; ++seed) {
    Problem p = make_problem(n, seed);
    ChainDelassus chain;
    chain.reserve(p.model, 64, 256);
    chain.setup(p.joints, p.contacts.data(), p.W_c.data(), p.rows.data(),
                static_cast<int>(p.contacts.size()), p.u_free);
    DenseDelassus dense(p.G, p.c);
    std::mt19937 rng(200 + seed);
    const Blocks B = random_blocks(p, rng);
    const NewtonBlocks J{p.rows.data(), static_cast<int>(p.rows.size()), B.D_a.data(),
                         B.D_b.data()};
    Eigen::VectorXd rhs = random_rhs(p.m, rng);
    Eigen::VectorXd d(p.m), dg(p.m), d_ref(p.m), dg_ref(p.m);
    ASSERT_TRUE(chain.solve_newton(J, rhs, d, dg));
    ASSERT_TRUE(dense.solve_newton(J, rhs, d_ref, dg_ref));
    const double scale = 1.0 + max_abs(d_ref);
    EXPECT_LT(max_abs(d - d_ref), 1e-8 * scale) << "n " << n << " seed " << seed;
    EXPECT_LT(max_abs(dg - p.G * d), 1e-9 * (1.0 + max_abs(dg)));
    // A chord step: the same matrix from the stored factors, for the same right-hand side
    // (the same direction) and for a new one (the dense LU's, and J d = rhs to rounding).
    Eigen::VectorXd d2(p.m), dg2(p.m);
    ASSERT_TRUE(chain.resolve_newton(rhs, d2, dg2));
    EXPECT_LT(max_abs(d2 - d), 1e-12 * scale) << "same rhs, n " << n << " seed " << seed;
    rhs = random_rhs(p.m, rng);
    ASSERT_TRUE(chain.resolve_newton(rhs, d, dg));
    ASSERT_TRUE(dense.resolve_newton(rhs, d_ref, dg_ref));
    EXPECT_LT(max_abs(d - d_ref), 1e-8 * (1.0 + max_abs(d_ref)))
        << "chord, n " << n << " seed " << seed;
    EXPECT_LT(max_abs(dg - p.G * d), 1e-9 * (1.0 + max_abs(dg)));
    EXPECT_LT(max_abs(B.Jm * d - rhs), 1e-9) << "chord residual, n " << n << " seed " << seed;
  }
}

// With implicit damping (engine/joint_damping.hpp) the chain operator is G_D = W^T M_D^-1 W,
//   M_D^-1 = M^-1 - M^-1 R (L^T M^-1 R + C)^-1 L^T M^-1,
// R the joints' force directions (W_J, and the torque directions f_h, f_v of (52)), L their rows
// read (W_J, and K_d dt times the damped rate's direction: f for `joint`, the body rates of
// (61)-(62) for `body`), C = diag(0, 0, 0, 0, 1, 1) per joint: built here densely from the
// paper's formulas. gamma, the end velocities, the damping torques the contact impulses add, the
// dense G (not symmetric for `body`: handed out by rows) and the Newton direction against dense
// linear algebra.
TEST_P(ChainDelassusTest, DampedOperatorMatchesBruteForce) {
  const int n = GetParam();
  if (n < 2) GTEST_SKIP() << "no joints";
  const double dt = 1e-3;
  for (ControlParams::Damping damping :
       {ControlParams::Damping::Body, ControlParams::Damping::Joint}) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      Problem p = make_problem(n, seed);
      p.model.control.damping = damping;
      p.model.control.K_hd = 300.0;
      p.model.control.K_vd = 150.0;
      const int nj = n - 1;
      JointDamping damp;
      damp.resize(p.model);
      std::vector<JointCommand> torque_free(nj), torque(nj);
      damp.apply(p.model, dt, p.P.data(), p.joints, p.u_free, torque_free.data());
      Eigen::MatrixXd Minv = Eigen::MatrixXd::Zero(6 * n, 6 * n);
      for (int i = 0; i < n; ++i)
        Minv.block<6, 6>(6 * i, 6 * i) = inverse_mass_diagonal(p.model, i).asDiagonal();
      Eigen::MatrixXd L = Eigen::MatrixXd::Zero(6 * n, 6 * nj), R = L;
      Eigen::VectorXd C = Eigen::VectorXd::Zero(6 * nj);
      const bool joint = damping == ControlParams::Damping::Joint;
      for (int j = 0; j < nj; ++j) {
        const Mat3 R_rel = p.P[j].R.transpose() * p.P[j + 1].R;
        R.block<12, 4>(6 * j, 6 * j) = p.joints.W_J[j];
        R.block<3, 1>(6 * j + 3, 6 * j + 4) = Vec3::UnitY();
        R.block<3, 1>(6 * j + 9, 6 * j + 4) = -R_rel.transpose() * Vec3::UnitY();
        R.block<3, 1>(6 * j + 3, 6 * j + 5) = R_rel * Vec3::UnitX();
        R.block<3, 1>(6 * j + 9, 6 * j + 5) = -Vec3::UnitX();
        L.block<12, 4>(6 * j, 6 * j) = p.joints.W_J[j];
        if (joint) {
          L.block<12, 2>(6 * j, 6 * j + 4) = R.block<12, 2>(6 * j, 6 * j + 4);
        } else {
          L(6 * j + 4, 6 * j + 4) = 1.0;   // (61): (omega_j)_2
          L(6 * j + 9, 6 * j + 5) = -1.0;  // (62): -(omega_(j+1))_1
        }
        L.col(6 * j + 4) *= 300.0 * dt;
        L.col(6 * j + 5) *= 150.0 * dt;
        C(6 * j + 4) = C(6 * j + 5) = 1.0;
      }
      const Eigen::MatrixXd A = L.transpose() * Minv * R + Eigen::MatrixXd(C.asDiagonal());
      const Eigen::MatrixXd X = A.partialPivLu().solve(L.transpose() * Minv);  // x = -X f
      const Eigen::MatrixXd MDinv = Minv - Minv * R * X;
      const Eigen::MatrixXd G = p.W.transpose() * MDinv * p.W;
      const Eigen::VectorXd c = p.W.transpose() * p.u_free;
      const std::string at = std::string(joint ? "joint" : "body") + ", n " + std::to_string(n) +
                             " seed " + std::to_string(seed);

      ChainDelassus chain;
      chain.reserve(p.model, 4, 4);
      chain.setup(p.joints, p.contacts.data(), p.W_c.data(), p.rows.data(),
                  static_cast<int>(p.contacts.size()), p.u_free, nullptr, &damp);
      std::mt19937 rng(300 + seed);
      std::normal_distribution<double> N(0.0, 1.0);
      Eigen::VectorXd Lambda(p.m), gamma(p.m), u;
      for (int k = 0; k < p.m; ++k) Lambda(k) = N(rng);
      chain.gamma(Lambda, gamma);
      const Eigen::VectorXd gamma_ref = G * Lambda + c;
      EXPECT_LT(max_abs(gamma - gamma_ref), 1e-11 * (1.0 + max_abs(gamma_ref))) << at;
      chain.velocity(Lambda, u);
      EXPECT_LT(max_abs(u - (p.u_free + MDinv * p.W * Lambda)), 1e-11) << at;
      // The damping law at u: L^T u + C x = 0 for the whole step's x (free part and contacts').
      chain.add_damping_torques(dt, torque.data());
      const Eigen::VectorXd x_contacts = -X * p.W * Lambda;
      Eigen::VectorXd Lu = L.transpose() * u;
      for (int j = 0; j < nj; ++j) {
        EXPECT_NEAR(torque[j].h, x_contacts(6 * j + 4) / dt, 1e-8 * (1.0 + std::abs(torque[j].h)))
            << at;
        EXPECT_NEAR(torque[j].v, x_contacts(6 * j + 5) / dt, 1e-8 * (1.0 + std::abs(torque[j].v)))
            << at;
        const double mu_h = (torque_free[j].h + torque[j].h) * dt;
        const double mu_v = (torque_free[j].v + torque[j].v) * dt;
        EXPECT_LT(std::abs(Lu(6 * j + 4) + mu_h), 1e-12) << at << " joint " << j;
        EXPECT_LT(std::abs(Lu(6 * j + 5) + mu_v), 1e-12) << at << " joint " << j;
        EXPECT_LT(Lu.segment<4>(6 * j).cwiseAbs().maxCoeff(), 1e-11) << at;  // W_J^T u = 0
      }
      const Eigen::MatrixXd Gd = chain.dense_G();
      const Eigen::MatrixXd Gt = G.transpose();  // column a: row a of G (the sweep's access)
      EXPECT_LT(max_abs(Gd - Gt), 1e-12 * (1.0 + max_abs(G))) << at;
      if (!joint && p.m > 1) {
        EXPECT_GT(max_abs(G - G.transpose()), 1e-6) << at;  // not symmetric
      }

      DenseDelassus dense(G, c);
      p.MJinv = MDinv;
      p.G = G;
      p.c = c;
      const Blocks B = random_blocks(p, rng);
      const NewtonBlocks J{p.rows.data(), static_cast<int>(p.rows.size()), B.D_a.data(),
                           B.D_b.data()};
      Eigen::VectorXd rhs = random_rhs(p.m, rng);
      Eigen::VectorXd d(p.m), dg(p.m), d_ref(p.m), dg_ref(p.m);
      ASSERT_TRUE(chain.solve_newton(J, rhs, d, dg)) << at;
      ASSERT_TRUE(dense.solve_newton(J, rhs, d_ref, dg_ref)) << at;
      EXPECT_LT(max_abs(d - d_ref), 1e-8 * (1.0 + max_abs(d_ref))) << at;
      EXPECT_LT(max_abs(dg - G * d), 1e-9 * (1.0 + max_abs(dg))) << at;
      rhs = random_rhs(p.m, rng);
      ASSERT_TRUE(chain.resolve_newton(rhs, d, dg)) << at;
      ASSERT_TRUE(dense.resolve_newton(rhs, d_ref, dg_ref)) << at;
      EXPECT_LT(max_abs(d - d_ref), 1e-8 * (1.0 + max_abs(d_ref))) << "chord, " << at;
      EXPECT_LT(max_abs(B.Jm * d - rhs), 1e-9) << "chord residual, " << at;
    }
  }
}

// Up to 4 contacts (12 rows) on a link of 6 freedoms: the Newton matrix is near-singular by
// design (only the eps regularisation keeps it regular), the directions are large, and forward
// errors follow the conditioning. What must hold is a backward error near rounding level:
// |J d - rhs| <= 1e-13 (1 + |J| |d|), for the solve and for a chord solve. Measured: up to
// 9e-15 with the pivoted 4x4 LU in the joint sweep, 3e-11 with a cofactor inverse there
// (the dense LU of the whole matrix: 5e-17).
TEST_P(ChainDelassusTest, OverConstrainedLinksSolveToRounding) {
  const int n = GetParam();
  for (unsigned seed = 1; seed <= 5; ++seed) {
    Problem p = make_problem(n, 40 + seed, 2);
    if (p.m == 0) continue;
    ChainDelassus chain;
    set_up(chain, p);
    std::mt19937 rng(300 + seed);
    const Blocks B = random_blocks(p, rng);
    const NewtonBlocks J{p.rows.data(), static_cast<int>(p.rows.size()), B.D_a.data(),
                         B.D_b.data()};
    const double norm_J = B.Jm.cwiseAbs().rowwise().sum().maxCoeff();
    for (int pass = 0; pass < 2; ++pass) {
      const Eigen::VectorXd rhs = random_rhs(p.m, rng);
      Eigen::VectorXd d(p.m), dg(p.m);
      ASSERT_TRUE(pass == 0 ? chain.solve_newton(J, rhs, d, dg) : chain.resolve_newton(rhs, d, dg));
      EXPECT_LT(max_abs(B.Jm * d - rhs), 1e-13 * (1.0 + norm_J * max_abs(d)))
          << "pass " << pass << ", n " << n << " seed " << seed << ", |d| " << max_abs(d);
      EXPECT_LT(max_abs(dg - p.G * d), 1e-12 * (1.0 + norm_J * max_abs(d)));
    }
  }
}

// 5 and 6 contacts on one link (15 and 18 rows on 6 freedoms: the elimination's runtime-size
// kernel; a link on the ground beside a box has 2 + 3): gamma, velocities, dense G and the
// Newton direction against brute-force dense algebra, the direction by its backward error
// (the matrix is near-singular by design, see above).
TEST_P(ChainDelassusTest, FiveAndSixContactsOnALinkMatchTheDenseOracle) {
  const int n = GetParam();
  for (const int extra : {5, 6}) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      Problem p = make_problem(n, 70 + seed, 1, extra);
      int on_link0 = 0;
      for (const ContactPoint& cp : p.contacts) on_link0 += cp.link == 0 ? 1 : 0;
      ASSERT_GE(on_link0, extra);
      ChainDelassus chain;
      chain.reserve(p.model, 4, 4);  // small: setup grows the buffers
      chain.setup(p.joints, p.contacts.data(), p.W_c.data(), p.rows.data(),
                  static_cast<int>(p.contacts.size()), p.u_free);
      std::mt19937 rng(500 + seed);
      Eigen::VectorXd Lambda = random_rhs(p.m, rng), gamma(p.m), u(6 * n);
      chain.gamma(Lambda, gamma);
      EXPECT_LT(max_abs(gamma - (p.G * Lambda + p.c)), 1e-12 * (1.0 + max_abs(gamma)))
          << extra << " contacts, n " << n << " seed " << seed;
      chain.velocity(Lambda, u);
      EXPECT_LT(max_abs(u - (p.u_free + p.MJinv * p.W * Lambda)), 1e-12 * (1.0 + max_abs(u)));
      EXPECT_LT(max_abs(Eigen::MatrixXd(chain.dense_G()) - p.G), 1e-12 * (1.0 + max_abs(p.G)));
      const Blocks B = random_blocks(p, rng);
      const NewtonBlocks J{p.rows.data(), static_cast<int>(p.rows.size()), B.D_a.data(),
                           B.D_b.data()};
      const double norm_J = B.Jm.cwiseAbs().rowwise().sum().maxCoeff();
      for (int pass = 0; pass < 2; ++pass) {
        const Eigen::VectorXd rhs = random_rhs(p.m, rng);
        Eigen::VectorXd d(p.m), dg(p.m);
        ASSERT_TRUE(pass == 0 ? chain.solve_newton(J, rhs, d, dg)
                              : chain.resolve_newton(rhs, d, dg));
        EXPECT_LT(max_abs(B.Jm * d - rhs), 1e-13 * (1.0 + norm_J * max_abs(d)))
            << extra << " contacts, pass " << pass << ", n " << n << " seed " << seed;
        EXPECT_LT(max_abs(dg - p.G * d), 1e-12 * (1.0 + norm_J * max_abs(d)));
      }
    }
  }
}

// Every contact of the chain on one branch at a time (separated: Lambda_N with no friction
// force; normal-only: r gamma_N with no friction force; stick; slip, the paper scene's links),
// on links of 0 to 4 contacts (every fixed-size kernel, 3 to 12 rows, frictionless contacts among
// them): the Newton direction and a chord on its factors against the dense LU, by the
// direction's backward error (many contacts on a link make J near-singular) and by the dense
// direction where J is well conditioned (condition number below 1e6: the difference within
// 2e-16 cond). Measured: backward errors up to 0.23 of the bound (stick), differences up to 0.15.
TEST_P(ChainDelassusTest, EveryBranchOnEveryContactMatchesDenseLu) {
  const int n = GetParam();
  struct Branch {
    const char* name;
    int normal, tangent;
  };
  // "mixed" draws each contact's branch, the last two alternate contact by contact (a link's
  // contacts on different branches). Seed 3 puts 3 more contacts on link 0 (sizes at run time).
  const Branch branches[] = {{"separated", 0, 0},
                             {"normal only", 1, 0},
                             {"stick", 1, 1},
                             {"slip", 1, 2},
                             {"stick, normal free", 0, 1},
                             {"slip, normal free", 0, 2},
                             {"mixed", -1, -1},
                             {"stick and normal only", 1, -2},
                             {"stick and slip", 1, -3}};
  int alternate = 0;
  for (unsigned seed = 1; seed <= 3; ++seed) {
    Problem p = make_problem(n, 90 + seed, 2, seed == 3 ? 3 : 0);
    if (p.m == 0) continue;
    ChainDelassus chain;
    set_up(chain, p);
    DenseDelassus dense(p.G, p.c);
    for (const Branch& br : branches) {
      std::mt19937 rng(700 + seed);
      std::uniform_int_distribution<int> draw(0, 2);
      const Blocks B = blocks_on(
          p, rng, [&] { return br.normal >= 0   ? br.normal
                               : draw(rng) == 0 ? 0
                                                : 1; },
          [&] {
            if (br.tangent >= 0) return br.tangent;
            if (br.tangent == -1) return draw(rng);
            return (alternate++ % 2) + (br.tangent == -3 ? 1 : 0);  // 0, 1, ... or 1, 2, ...
          });
      const NewtonBlocks J{p.rows.data(), static_cast<int>(p.rows.size()), B.D_a.data(),
                           B.D_b.data()};
      const double norm_J = B.Jm.cwiseAbs().rowwise().sum().maxCoeff();
      Eigen::FullPivLU<Eigen::MatrixXd> lu(B.Jm);
      const double cond = lu.rcond() > 0.0 ? 1.0 / lu.rcond() : 1e300;
      for (int pass = 0; pass < 2; ++pass) {
        const Eigen::VectorXd rhs = random_rhs(p.m, rng);
        Eigen::VectorXd d(p.m), dg(p.m), d_ref(p.m), dg_ref(p.m);
        ASSERT_TRUE(pass == 0 ? chain.solve_newton(J, rhs, d, dg)
                              : chain.resolve_newton(rhs, d, dg));
        ASSERT_TRUE(pass == 0 ? dense.solve_newton(J, rhs, d_ref, dg_ref)
                              : dense.resolve_newton(rhs, d_ref, dg_ref));
        EXPECT_LT(max_abs(B.Jm * d - rhs), 1e-13 * (1.0 + norm_J * max_abs(d)))
            << br.name << ", pass " << pass << ", n " << n << " seed " << seed;
        EXPECT_LT(max_abs(dg - p.G * d), 1e-12 * (1.0 + norm_J * max_abs(d))) << br.name;
        if (cond < 1e6) {
          EXPECT_LT(max_abs(d - d_ref), 2e-16 * cond * (1.0 + max_abs(d_ref)))
              << br.name << ", pass " << pass << ", n " << n << " seed " << seed << ", cond "
              << cond;
        }
      }
    }
  }
}

TEST(ChainDelassus, ResolveBeforeAnyFactorSolvesNothing) {
  Problem p = make_problem(5, 3);
  ChainDelassus chain;
  chain.reserve(p.model, 64, 256);
  chain.setup(p.joints, p.contacts.data(), p.W_c.data(), p.rows.data(),
              static_cast<int>(p.contacts.size()), p.u_free);
  Eigen::VectorXd rhs = Eigen::VectorXd::Ones(p.m), d(p.m), dg(p.m);
  EXPECT_FALSE(chain.resolve_newton(rhs, d, dg));
  DenseDelassus dense(p.G, p.c);
  EXPECT_FALSE(dense.resolve_newton(rhs, d, dg));
}

INSTANTIATE_TEST_SUITE_P(Links, ChainDelassusTest, ::testing::Values(1, 2, 5, 11));

}  // namespace
}  // namespace snake
