#include <gtest/gtest.h>

#include <cmath>

#include "engine/control.hpp"
#include "engine/kinematics.hpp"
#include "engine/state.hpp"
#include "tests/engine_test_util.hpp"

namespace snake {
namespace {

TEST(Kinematics, RotationIsOrthonormalWithDeterminantOne) {
  std::mt19937 rng(1);
  double worst = 0.0;
  for (int k = 0; k < 1000; ++k) {
    const Mat3 R = rotation(test::random_p(rng));
    worst = std::max(worst, (R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff());
    worst = std::max(worst, std::abs(R.determinant() - 1.0));
  }
  EXPECT_LT(worst, 1e-14);
}

TEST(Kinematics, RotationEqualsHHbarTranspose) {
  std::mt19937 rng(2);
  for (int k = 0; k < 100; ++k) {
    const Vec4 p = test::random_p(rng);
    EXPECT_LT((H_of(p) * Hbar_of(p).transpose() - rotation(p)).cwiseAbs().maxCoeff(), 1e-15);
  }
}

TEST(Kinematics, PdotKeepsUnitNormToFirstOrder) {
  std::mt19937 rng(3);
  for (int k = 0; k < 100; ++k) {
    const Vec4 p = test::random_p(rng);
    const Vec3 w(0.3 * k, -1.0, 2.0);
    EXPECT_NEAR(p.dot(p_dot(p, w)), 0.0, 1e-14);
  }
}

TEST(Kinematics, PdotMatchesBodyAngularVelocity) {
  // Rdot = R omega~ (eq. 4): compare (R(p + h pdot) - R(p - h pdot)) / 2h with R omega~.
  std::mt19937 rng(4);
  double worst = 0.0;
  for (int k = 0; k < 200; ++k) {
    const Vec4 p = test::random_p(rng);
    const Vec3 w = Vec3::Random();
    const double h = 1e-6;
    const Vec4 pd = p_dot(p, w);
    const Mat3 Rdot = (rotation(p + h * pd) - rotation(p - h * pd)) / (2 * h);
    worst = std::max(worst, (Rdot - rotation(p) * skew(w)).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst, 1e-8);
}

TEST(Kinematics, EulerParametersRoundTrip) {
  std::mt19937 rng(5);
  for (int k = 0; k < 500; ++k) {
    Vec4 p = test::random_p(rng);
    if (p(0) < 0) p = -p;
    EXPECT_LT((euler_parameters(rotation(p)) - p).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Kinematics, InitialStateIsStraightFlatAndCentred) {
  Model model;
  StartParams st;
  st.position = Eigen::Vector2d(1.0, -2.0);
  st.heading = 0.7;
  st.height = 0.05;
  const State s = initial_state(model, st);
  const Vec3 cg = center_of_gravity(model, s.q);
  EXPECT_NEAR(cg.x(), 1.0, 1e-14);
  EXPECT_NEAR(cg.y(), -2.0, 1e-14);
  EXPECT_NEAR(cg.z(), 0.05 + model.link.L_SC, 1e-14);
  const LinkPose head = link_pose(s.q, model.n - 1), tail = link_pose(s.q, 0);
  EXPECT_NEAR(head.e_z.x(), std::cos(0.7), 1e-14);
  EXPECT_NEAR(head.e_z.y(), std::sin(0.7), 1e-14);
  EXPECT_NEAR(head.R.col(1).z(), 1.0, 1e-14);           // e_y^B vertical
  EXPECT_GT((head.r_G - tail.r_G).dot(head.e_z), 0.0);  // link n is the head
}

TEST(JointAngles, RoundTripThroughRyRx) {
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> U(-1.4, 1.4);
  for (int k = 0; k < 500; ++k) {
    const double ah = U(rng), av = U(rng);
    const Mat3 Ri = rotation(test::random_p(rng));
    const Mat3 Rrel = Eigen::AngleAxisd(ah, Vec3::UnitY()).toRotationMatrix() *
                      Eigen::AngleAxisd(av, Vec3::UnitX()).toRotationMatrix();
    const JointAngles a = joint_angles(Ri, Ri * Rrel);
    EXPECT_NEAR(a.alpha_h, ah, 1e-12);
    EXPECT_NEAR(a.alpha_v, av, 1e-12);
  }
}

}  // namespace
}  // namespace snake
