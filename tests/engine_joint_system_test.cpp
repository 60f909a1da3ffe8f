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

TEST(JointSystem, SweepsMatchDenseProducts) {
  Model model;
  model.n = 7;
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
    EXPECT_LT((b - d.W.transpose() * v).lpNorm<Eigen::Infinity>(), 1e-14) << k;

    Eigen::VectorXd w = v;
    js.add_impulse(x, w);
    const Eigen::VectorXd w_dense = v + MW * x;  // entries up to ~1e3 (Theta_axial^-1 ~ 180)
    EXPECT_LT((w - w_dense).lpNorm<Eigen::Infinity>(), 1e-15 * w_dense.lpNorm<Eigen::Infinity>())
        << k;

    Eigen::VectorXd y = x;
    js.solve(y);
    const Eigen::VectorXd y_dense = A.ldlt().solve(x);
    EXPECT_LT((y - y_dense).lpNorm<Eigen::Infinity>(), 1e-11 * y_dense.lpNorm<Eigen::Infinity>())
        << k;

    // forward: L z = b with D^-1 between, so b^T A^-1 b = z^T D^-1 z.
    Eigen::VectorXd z = x;
    js.forward(0, z);
    double zDz = 0.0;
    for (int j = 0; j < nj; ++j)
      zDz += z.segment<4>(4 * j).dot(js.thomas.pivot_inverse(j) * z.segment<4>(4 * j));
    EXPECT_NEAR(zDz, x.dot(y_dense), 1e-11 * std::abs(x.dot(y_dense))) << k;

    Eigen::VectorXd v_c = v, rhs(4 * nj), lambda(4 * nj);
    js.remove_violation(v_c, rhs, lambda);
    const Eigen::VectorXd lambda_dense = -A.ldlt().solve(d.W.transpose() * v);
    EXPECT_LT((lambda - lambda_dense).lpNorm<Eigen::Infinity>(),
              1e-11 * lambda_dense.lpNorm<Eigen::Infinity>())
        << k;
    EXPECT_LT((v_c - (v + MW * lambda_dense)).lpNorm<Eigen::Infinity>(), 1e-12) << k;
    EXPECT_LT((d.W.transpose() * v_c).lpNorm<Eigen::Infinity>(), 1e-12) << k;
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
    Mat4 X_prev = Mat4::Zero();
    for (int i = 0; i < nj; ++i) {
      const Vec6& Ma = js.Minv[static_cast<std::size_t>(i)];
      const Vec6& Mb = js.Minv[static_cast<std::size_t>(i) + 1];
      const Mat43& BaT = js.BT_front[static_cast<std::size_t>(i)];
      const Mat43& BbT = js.BT_rear[static_cast<std::size_t>(i)];
      const Mat43 BbTs = BbT * Mb.tail<3>().asDiagonal();
      Mat4 D;
      D.noalias() = (BaT * Ma.tail<3>().asDiagonal()) * BaT.transpose();
      D.noalias() += BbTs * BbT.transpose();
      D.topLeftCorner<3, 3>().diagonal().array() += Ma(0) + Mb(0);
      if (i > 0) {
        ASSERT_TRUE(same(js.thomas.X(i - 1), X_prev)) << k << " " << i;
        D.noalias() -= js.thomas.lower(i) * X_prev;
      }
      const Mat4 D_inv = D.inverse();
      EXPECT_TRUE(same(js.thomas.pivot_inverse(i), D_inv)) << k << " " << i;
      if (i + 1 < nj) {
        Mat4 A_next;
        A_next.noalias() = BbTs * js.BT_front[static_cast<std::size_t>(i) + 1].transpose();
        A_next.topLeftCorner<3, 3>().diagonal().array() -= Mb(0);
        const Mat4 A_lower = A_next.transpose();
        EXPECT_TRUE(same(js.thomas.lower(i + 1), A_lower)) << k << " " << i;
        X_prev.noalias() = D_inv * A_next;
      }
    }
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
