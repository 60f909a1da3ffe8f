// Every force direction w of engine/ against a central finite difference of its gap along
// qdot = F(q) u: gamma = w^T u = dg/dt (paper-notes: "test each one against a central difference").
#include <gtest/gtest.h>

#include <cmath>

#include "engine/ground.hpp"
#include "engine/joints.hpp"
#include "tests/engine_test_util.hpp"

namespace snake {
namespace {

struct Worst {
  double err = 0.0;
  int sample = -1;
  void add(double e, int k) {
    if (e > err) {
      err = e;
      sample = k;
    }
  }
};

TEST(ForceDirections, GroundNormalMatchesGapDerivative) {
  Model model;
  model.n = 1;
  std::mt19937 rng(11);
  Worst w;
  for (int k = 0; k < 500; ++k) {
    const State s = test::random_state(model, rng);
    const LinkPose P = link_pose(s.q, 0);
    for (bool front : {true, false}) {
      const ContactPoint c = ground_contact(model, FrictionPoint::SphereCentre, P, 0, front);
      const double fd = test::flow_derivative(model, s, [&](const Eigen::VectorXd& q) {
        return ground_gap(model, link_pose(q, 0), 0, front);
      });
      w.add(std::abs(c.w_N.dot(s.u.head<6>()) - fd), k);
    }
  }
  EXPECT_LT(w.err, 1e-8) << "worst sample " << w.sample;
}

TEST(ForceDirections, GroundTangentsMatchSphereCentreVelocity) {
  Model model;
  model.n = 1;
  std::mt19937 rng(12);
  Worst w;
  for (int k = 0; k < 500; ++k) {
    const State s = test::random_state(model, rng);
    const LinkPose P = link_pose(s.q, 0);
    for (bool front : {true, false}) {
      const ContactPoint c = ground_contact(model, FrictionPoint::SphereCentre, P, 0, front);
      for (int zeta = 0; zeta < 2; ++zeta) {
        const double fd = test::flow_derivative(model, s, [&](const Eigen::VectorXd& q) {
          const LinkPose Q = link_pose(q, 0);
          return (front ? S_F(Q, model.link.L_GS) : S_R(Q, model.link.L_GS))(zeta);
        });
        const Vec6& wt = zeta == 0 ? c.w_T1 : c.w_T2;
        w.add(std::abs(wt.dot(s.u.head<6>()) - fd), k);
      }
    }
  }
  EXPECT_LT(w.err, 1e-8) << "worst sample " << w.sample;
}

TEST(ForceDirections, GroundTangentsMatchContactPointVelocity) {
  // FrictionPoint::ContactPoint: the material point of the sphere at S - L_SC e_z^I.
  Model model;
  model.n = 1;
  std::mt19937 rng(13);
  Worst w;
  for (int k = 0; k < 500; ++k) {
    const State s = test::random_state(model, rng);
    const LinkPose P = link_pose(s.q, 0);
    for (bool front : {true, false}) {
      const ContactPoint c = ground_contact(model, FrictionPoint::ContactPoint, P, 0, front);
      const Vec3 C_B = P.R.transpose() * (c.point - P.r_G);  // frozen in the body
      for (int zeta = 0; zeta < 2; ++zeta) {
        const double fd = test::flow_derivative(model, s, [&](const Eigen::VectorXd& q) {
          const LinkPose Q = link_pose(q, 0);
          return (Q.r_G + Q.R * C_B)(zeta);
        });
        const Vec6& wt = zeta == 0 ? c.w_T1 : c.w_T2;
        w.add(std::abs(wt.dot(s.u.head<6>()) - fd), k);
      }
    }
  }
  EXPECT_LT(w.err, 1e-8) << "worst sample " << w.sample;
}

TEST(ForceDirections, JointDirectionsMatchJointGapDerivatives) {
  Model model;
  model.n = 2;
  std::mt19937 rng(14);
  Worst w[4];
  for (int k = 0; k < 500; ++k) {
    const State s = test::random_state(model, rng);
    const Mat12x4 W = joint_force_directions(model, 0, link_pose(s.q, 0), link_pose(s.q, 1));
    const Eigen::Matrix<double, 12, 1> u = s.u;
    for (int chi = 0; chi < 4; ++chi) {
      const double fd = test::flow_derivative(model, s, [&](const Eigen::VectorXd& q) {
        return joint_gaps(model, 0, link_pose(q, 0), link_pose(q, 1))(chi);
      });
      w[chi].add(std::abs(W.col(chi).dot(u) - fd), k);
    }
  }
  for (int chi = 0; chi < 4; ++chi)
    EXPECT_LT(w[chi].err, 1e-8) << "chi " << chi << " sample " << w[chi].sample;
}

}  // namespace
}  // namespace snake
