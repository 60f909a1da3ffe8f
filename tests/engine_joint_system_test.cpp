// The joint system's sweeps (engine/joint_system.hpp: W_J^T v, M^-1 W_J x, the block Thomas solve
// of A = W_J^T M^-1 W_J, the joint-consistent part of v) against the same products with the
// whole W_J and M^-1 as dense matrices; and the in-place link poses against link_pose (issue 29
// rewrote these loops to keep their numbers).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cstring>
#include <random>
#include <vector>

#include "engine/dynamics.hpp"
#include "engine/joint_system.hpp"
#include "engine/kinematics.hpp"
#include "tests/engine_test_util.hpp"

namespace snake {
namespace {

struct Dense {
  Eigen::MatrixXd W;     // 6n x 4(n-1): W_J's blocks at their links
  Eigen::VectorXd Minv;  // 6n: the diagonal of M^-1
};

Dense dense_of(const Model& model, const JointSystem& js) {
  Dense d;
  d.W.setZero(6 * model.n, 4 * js.nj);
  for (int j = 0; j < js.nj; ++j) d.W.block<12, 4>(6 * j, 4 * j) = js.W_J[j];
  d.Minv.resize(6 * model.n);
  for (int i = 0; i < model.n; ++i) d.Minv.segment<6>(6 * i) = inverse_mass_diagonal(model, i);
  return d;
}

// At 1, 2, 3, 6, 10 and 11 joints: the twisted factor's meeting row at odd and even sizes.
TEST(JointSystem, SweepsMatchDenseProducts) {
  for (int n : {2, 3, 4, 7, 11, 12}) {
    Model model;
    model.n = n;
    std::mt19937 rng(29);
    std::uniform_real_distribution<double> U(-1.0, 1.0);
    JointSystem js;
    js.resize(model);
    std::vector<LinkPose> P(static_cast<std::size_t>(model.n));
    const int nj = js.nj;
    for (int k = 0; k < 10; ++k) {
      const State s = test::random_state(model, rng);
      link_poses(model, s.q, P.data());
      js.factor(model, P.data());
      const Dense d = dense_of(model, js);
      const Eigen::MatrixXd MW = d.Minv.asDiagonal() * d.W;
      const Eigen::MatrixXd A = d.W.transpose() * MW;
      Eigen::VectorXd v = s.u, x(4 * nj);
      for (int r = 0; r < 4 * nj; ++r) x(r) = U(rng);

      Eigen::VectorXd b(4 * nj);
      js.velocities(v, b);
      EXPECT_LT((b - d.W.transpose() * v).lpNorm<Eigen::Infinity>(), 1e-14) << n << " " << k;

      Eigen::VectorXd w = v;
      js.add_impulse(x, w);
      const Eigen::VectorXd w_dense = v + MW * x;  // entries up to ~1e3 (Theta_axial^-1 ~ 180)
      EXPECT_LT((w - w_dense).lpNorm<Eigen::Infinity>(), 1e-15 * w_dense.lpNorm<Eigen::Infinity>())
          << n << " " << k;

      Eigen::VectorXd y = x;
      js.solve(y);
      const Eigen::VectorXd y_dense = A.ldlt().solve(x);
      EXPECT_LT((y - y_dense).lpNorm<Eigen::Infinity>(), 1e-11 * y_dense.lpNorm<Eigen::Infinity>())
          << n << " " << k;

      // forward: N z = b with Delta^-1 between, so b^T A^-1 b = z^T Delta^-1 z.
      Eigen::VectorXd z = x;
      js.forward(0, nj - 1, z);
      double zDz = 0.0;
      for (int j = 0; j < nj; ++j)
        zDz += z.segment<4>(4 * j).dot(js.thomas.pivot_inverse(j) * z.segment<4>(4 * j));
      EXPECT_NEAR(zDz, x.dot(y_dense), 1e-11 * std::abs(x.dot(y_dense))) << n << " " << k;

      Eigen::VectorXd v_c = v, rhs(4 * nj), lambda(4 * nj);
      js.remove_violation(v_c, rhs, lambda);
      const Eigen::VectorXd lambda_dense = -A.ldlt().solve(d.W.transpose() * v);
      EXPECT_LT((lambda - lambda_dense).lpNorm<Eigen::Infinity>(),
                1e-11 * lambda_dense.lpNorm<Eigen::Infinity>())
          << n << " " << k;
      EXPECT_LT((v_c - (v + MW * lambda_dense)).lpNorm<Eigen::Infinity>(), 1e-12) << n << " " << k;
      EXPECT_LT((d.W.transpose() * v_c).lpNorm<Eigen::Infinity>(), 1e-12) << n << " " << k;
    }
  }
}

// Every block of the factor is the same bits as the whole 4x3 by 3x4 products written out here:
// a guard for rewrites of factor's products that must keep the bytes (issue 29 tried one on the
// zeros of each side's B^T: the same bits, but slower; docs/measurements.md).
TEST(JointSystem, FactorBlocksAreTheFullProductsBitForBit) {
  using Mat4 = Eigen::Matrix4d;
  Model model;
  model.n = 8;
  std::mt19937 rng(37);
  JointSystem js;
  js.resize(model);
  std::vector<LinkPose> P(static_cast<std::size_t>(model.n));
  const int nj = js.nj;
  auto same = [](const Mat4& a, const Mat4& b) {
    return std::memcmp(a.data(), b.data(), sizeof(Mat4)) == 0;
  };
  for (int k = 0; k < 10; ++k) {
    const State s = test::random_state(model, rng);
    link_poses(model, s.q, P.data());
    js.factor(model, P.data());
    // Row i's blocks: BaTs / BbTs the sides' B^T times the links' Theta^-1.
    auto BaTs = [&](int i) -> Mat43 {
      return js.BT_front[static_cast<std::size_t>(i)] *
             js.Minv[static_cast<std::size_t>(i)].tail<3>().asDiagonal();
    };
    auto BbTs = [&](int i) -> Mat43 {
      return js.BT_rear[static_cast<std::size_t>(i)] *
             js.Minv[static_cast<std::size_t>(i) + 1].tail<3>().asDiagonal();
    };
    auto A_next = [&](int i) {  // A_(i,i+1)
      Mat4 A;
      A.noalias() = BbTs(i) * js.BT_front[static_cast<std::size_t>(i) + 1].transpose();
      A.topLeftCorner<3, 3>().diagonal().array() -= js.Minv[static_cast<std::size_t>(i) + 1](0);
      return A;
    };
    auto A_prev = [&](int i) {  // A_(i,i-1)
      Mat4 A;
      A.noalias() = BaTs(i) * js.BT_rear[static_cast<std::size_t>(i) - 1].transpose();
      A.topLeftCorner<3, 3>().diagonal().array() -= js.Minv[static_cast<std::size_t>(i)](0);
      return A;
    };
    std::vector<Mat4> X(static_cast<std::size_t>(nj), Mat4::Zero());
    int rows = 0;
    js.thomas.for_each_row([&](int i, auto side) {
      constexpr int S = decltype(side)::value;
      ++rows;
      const auto u = static_cast<std::size_t>(i);
      Mat4 D;
      D.noalias() = BaTs(i) * js.BT_front[u].transpose();
      D.noalias() += BbTs(i) * js.BT_rear[u].transpose();
      D.topLeftCorner<3, 3>().diagonal().array() += js.Minv[u](0) + js.Minv[u + 1](0);
      if (S != kTailRow && i > 0) {
        EXPECT_TRUE(same(js.thomas.lower(i), Mat4(A_next(i - 1).transpose()))) << k << " " << i;
        D.noalias() -= js.thomas.lower(i) * X[u - 1];
      }
      if (S != kHeadRow && i + 1 < nj) {
        EXPECT_TRUE(same(js.thomas.upper(i), Mat4(A_prev(i + 1).transpose()))) << k << " " << i;
        D.noalias() -= js.thomas.upper(i) * X[u + 1];
      }
      const Mat4 D_inv = D.inverse();
      EXPECT_TRUE(same(js.thomas.pivot_inverse(i), D_inv)) << k << " " << i;
      if (S == kHeadRow) X[u].noalias() = D_inv * A_next(i);
      if (S == kTailRow) X[u].noalias() = D_inv * A_prev(i);
      if (S != kMeetRow) {
        EXPECT_TRUE(same(js.thomas.X(i), X[u])) << k << " " << i;
      }
    });
    EXPECT_EQ(rows, nj);
  }
}

// link_poses writes each pose in place (issue 29): the same bits as link_pose, R = rotation(p)
// and e_z = R's third column; advance is q + h F(q) u link by link.
TEST(Kinematics, InPlacePosesAndAdvanceAreTheByValueOnes) {
  Model model;
  model.n = 6;
  std::mt19937 rng(31);
  std::vector<LinkPose> P(static_cast<std::size_t>(model.n));
  for (int k = 0; k < 10; ++k) {
    State s = test::random_state(model, rng);
    s.q.segment<4>(3) *= 1.01;  // not quite unit: link_poses normalises
    link_poses(model, s.q, P.data());
    for (int i = 0; i < model.n; ++i) {
      const LinkPose& Pi = P[static_cast<std::size_t>(i)];
      const LinkPose Q = link_pose(s.q, i);
      EXPECT_EQ(std::memcmp(Pi.r_G.data(), Q.r_G.data(), sizeof(Vec3)), 0) << k << " " << i;
      EXPECT_EQ(std::memcmp(Pi.p.data(), Q.p.data(), sizeof(Vec4)), 0) << k << " " << i;
      EXPECT_EQ(std::memcmp(Pi.R.data(), Q.R.data(), sizeof(Mat3)), 0) << k << " " << i;
      EXPECT_EQ(std::memcmp(Pi.e_z.data(), Q.e_z.data(), sizeof(Vec3)), 0) << k << " " << i;
      EXPECT_NEAR(Pi.p.norm(), 1.0, 1e-15);
      EXPECT_LT((Pi.R - rotation(Pi.p)).lpNorm<Eigen::Infinity>(), 1e-15) << k << " " << i;
      EXPECT_LT((Pi.R - H_of(Pi.p) * Hbar_of(Pi.p).transpose()).lpNorm<Eigen::Infinity>(), 1e-15);
      EXPECT_EQ(Pi.e_z, Pi.R.col(2));
    }
    const double h = 5e-4;
    Eigen::VectorXd q_out(7 * model.n), qdot(7 * model.n);
    advance(model, s.q, s.u, h, q_out);
    q_dot(model, s.q, s.u, qdot);
    EXPECT_LT((q_out - (s.q + h * qdot)).lpNorm<Eigen::Infinity>(), 1e-15) << k;
    for (int i = 0; i < model.n; ++i)
      EXPECT_LT((qdot.segment<4>(7 * i + 3) -
                 0.5 * Hbar_of(s.q.segment<4>(7 * i + 3)).transpose() * s.u.segment<3>(6 * i + 3))
                    .lpNorm<Eigen::Infinity>(),
                1e-15);
  }
}

}  // namespace
}  // namespace snake
