// Every force direction w of engine/ against a central finite difference of its gap along
// qdot = F(q) u: gamma = w^T u = dg/dt (paper-notes: "test each one against a central difference").
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstring>

#include "engine/force_directions.hpp"
#include "engine/friction_law.hpp"
#include "engine/ground.hpp"
#include "engine/joint_system.hpp"
#include "engine/joints.hpp"
#include "geometry/cylinder_contact.hpp"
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
      ContactPoint c = ground_contact(model, P, 0, front);
      const ForceDirections W = force_directions(model, FrictionPoint::SphereCentre, P, c);
      const double fd = test::flow_derivative(model, s, [&](const Eigen::VectorXd& q) {
        return ground_gap(model, link_pose(q, 0), 0, front);
      });
      w.add(std::abs(W.w_N.dot(s.u.head<6>()) - fd), k);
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
      ContactPoint c = ground_contact(model, P, 0, front);
      const ForceDirections W = force_directions(model, FrictionPoint::SphereCentre, P, c);
      for (int zeta = 0; zeta < 2; ++zeta) {
        const double fd = test::flow_derivative(model, s, [&](const Eigen::VectorXd& q) {
          const LinkPose Q = link_pose(q, 0);
          return (front ? S_F(Q, model.link.L_GS) : S_R(Q, model.link.L_GS))(zeta);
        });
        const Vec6& wt = zeta == 0 ? W.w_T1 : W.w_T2;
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
      ContactPoint c = ground_contact(model, P, 0, front);
      const ForceDirections W = force_directions(model, FrictionPoint::ContactPoint, P, c);
      const Vec3 C_B = P.R.transpose() * (c.point - P.r_G);  // frozen in the body
      for (int zeta = 0; zeta < 2; ++zeta) {
        const double fd = test::flow_derivative(model, s, [&](const Eigen::VectorXd& q) {
          const LinkPose Q = link_pose(q, 0);
          return (Q.r_G + Q.R * C_B)(zeta);
        });
        const Vec6& wt = zeta == 0 ? W.w_T1 : W.w_T2;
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

// The joint system's B^T (rows 3-5 and 9-11 of W_J, transposed), written by
// joint_force_directions beside W_J, is W_J's own rows, and W_J the by-value one, bit for bit;
// the structural zeros and +-I3 of the translational rows as in (40).
TEST(ForceDirections, JointDirectionsWithTheirTransposesAreTheSameNumbers) {
  Model model;
  model.n = 2;
  std::mt19937 rng(16);
  for (int k = 0; k < 200; ++k) {
    const State s = test::random_state(model, rng);
    const LinkPose P0 = link_pose(s.q, 0), P1 = link_pose(s.q, 1);
    Mat12x4 W;
    Eigen::Matrix<double, 4, 3> BT_i, BT_next;
    joint_force_directions(model, 0, P0, P1, W, BT_i, BT_next);
    const Mat12x4 W_value = joint_force_directions(model, 0, P0, P1);
    const Eigen::Matrix<double, 4, 3> front = W.block<3, 4>(3, 0).transpose();
    const Eigen::Matrix<double, 4, 3> rear = W.block<3, 4>(9, 0).transpose();
    ASSERT_TRUE(W == W_value) << "sample " << k;
    ASSERT_TRUE(BT_i == front) << "sample " << k;
    ASSERT_TRUE(BT_next == rear) << "sample " << k;
    Mat12x4 structure = Mat12x4::Zero();
    structure.block<3, 3>(0, 0).setIdentity();
    structure.block<3, 3>(6, 0) = -Mat3::Identity();
    const Eigen::Matrix<double, 3, 4> top = W.topRows<3>(), mid = W.middleRows<3>(6);
    ASSERT_TRUE(top == structure.topRows<3>()) << "sample " << k;
    ASSERT_TRUE(mid == structure.middleRows<3>(6)) << "sample " << k;
    ASSERT_TRUE(W.row(5).head<3>().isZero(0.0) && W.row(11).head<3>().isZero(0.0));
  }
}

// JointSystem writes W_J's constant entries (+-I3, zeros) once at resize and only the pose
// entries at each factor (issue 29): after factors at two configurations its W_J and B^T are
// joint_force_directions' at the last one, bit for bit (signed zeros too).
TEST(ForceDirections, JointSystemHoldsTheWholeWJ) {
  Model model;
  model.n = 5;
  std::mt19937 rng(17);
  JointSystem js;
  js.resize(model);
  std::vector<LinkPose> P(static_cast<std::size_t>(model.n));
  for (int k = 0; k < 20; ++k) {
    const State s = test::random_state(model, rng);
    for (int i = 0; i < model.n; ++i) P[static_cast<std::size_t>(i)] = link_pose(s.q, i);
    js.factor(model, P.data());
    for (int j = 0; j + 1 < model.n; ++j) {
      Mat12x4 W;
      Eigen::Matrix<double, 4, 3> BT_i, BT_next;
      joint_force_directions(model, j, P[static_cast<std::size_t>(j)],
                             P[static_cast<std::size_t>(j) + 1], W, BT_i, BT_next);
      ASSERT_EQ(std::memcmp(W.data(), js.W_J[j].data(), sizeof(W)), 0) << k << " " << j;
      ASSERT_EQ(std::memcmp(BT_i.data(), js.BT_front[j].data(), sizeof(BT_i)), 0) << k;
      ASSERT_EQ(std::memcmp(BT_next.data(), js.BT_rear[j].data(), sizeof(BT_next)), 0) << k;
    }
  }
}

// The in-place forms the stepper uses (issue 29) give the by-value ones' numbers: a ground
// contact written into a default ContactPoint, and force directions written over any W.
// Two ways to the same W and friction frame of a contact: the same numbers bit for bit.
void expect_same_directions(const ContactPoint& a, const ContactPoint& b, const ForceDirections& Wa,
                            const ForceDirections& Wb) {
  EXPECT_EQ(Wa.w_N, Wb.w_N);
  EXPECT_EQ(Wa.w_T1, Wb.w_T1);
  EXPECT_EQ(Wa.w_T2, Wb.w_T2);
  EXPECT_EQ(a.t1, b.t1);
  EXPECT_EQ(a.t2, b.t2);
  EXPECT_EQ(a.friction_scale, b.friction_scale);
  EXPECT_EQ(a.friction_scale_backward, b.friction_scale_backward);
}

TEST(ForceDirections, InPlaceFormsAreTheByValueOnes) {
  Model model;
  model.n = 3;
  model.ground_friction.kind = FrictionLaw::Kind::Anisotropic;
  model.ground_friction.mu_along = 0.05;
  model.ground_friction.mu_across = 0.5;
  std::mt19937 rng(18);
  for (int k = 0; k < 50; ++k) {
    const State s = test::random_state(model, rng);
    const int i = k % model.n;
    const bool front = k % 2 == 0;
    const LinkPose P = link_pose(s.q, i);
    ContactPoint a = ground_contact(model, P, i, front), b;
    set_ground_contact(model, P, i, front, b);
    EXPECT_EQ(a.link, b.link);
    EXPECT_EQ(a.target, b.target);
    EXPECT_EQ(a.g, b.g);
    EXPECT_EQ(a.mu, b.mu);
    EXPECT_EQ(a.point, b.point);
    EXPECT_EQ(a.normal, b.normal);
    EXPECT_EQ(a.axis_point, b.axis_point);
    EXPECT_EQ(a.axis_s, b.axis_s);
    EXPECT_TRUE(a.normal_form == b.normal_form);
    for (FrictionPoint fp : {FrictionPoint::SphereCentre, FrictionPoint::ContactPoint}) {
      ContactPoint ca = a, cb = b;
      const ForceDirections Wa = force_directions(model, fp, P, ca);
      ForceDirections Wb;
      Wb.w_N.setConstant(7.0);
      Wb.w_T1.setConstant(7.0);
      Wb.w_T2.setConstant(7.0);
      force_directions(model, fp, P, cb, Wb);
      expect_same_directions(ca, cb, Wa, Wb);
    }
  }
}

// The stepper's ground spheres (the plane's frame in B_i once a link, body_frame, and
// ground_force_directions) give the general forms' numbers bit for bit: w_N of (32) as
// axis_force_direction, W_T and the contact's tangents and scales as apply_friction_law with
// its own rotation products, for every law, both friction points and an inclined plane.
TEST(ForceDirections, GroundSpheresFromTheLinkFrameAreTheGeneralForms) {
  Model model;
  model.n = 3;
  model.ground_frame = Eigen::AngleAxisd(0.3, Vec3(0.2, -0.5, 0.1).normalized()).toRotationMatrix();
  std::mt19937 rng(19);
  for (FrictionLaw::Kind kind :
       {FrictionLaw::Kind::Isotropic, FrictionLaw::Kind::Anisotropic, FrictionLaw::Kind::Scales}) {
    model.ground_friction.kind = kind;
    model.ground_friction.mu_along = 0.05;
    model.ground_friction.mu_backward = 0.2;
    model.ground_friction.mu_across = 0.5;
    for (int k = 0; k < 40; ++k) {
      const State s = test::random_state(model, rng);
      const int i = k % model.n;
      const LinkPose P = link_pose(s.q, i);
      const BodyFrame B = body_frame(P, model.ground_frame.col(2), model.ground_frame.col(0),
                                     model.ground_frame.col(1));
      for (bool front : {true, false})
        for (FrictionPoint fp : {FrictionPoint::SphereCentre, FrictionPoint::ContactPoint}) {
          ContactPoint a = ground_contact(model, P, i, front), b;
          set_ground_contact(model, model.ground_friction.max_mu(), P, i, front, b);
          EXPECT_EQ(a.g, b.g);
          EXPECT_EQ(a.point, b.point);
          EXPECT_EQ(a.mu, b.mu);
          ForceDirections Wa, Wb;
          Wa.w_N = axis_force_direction(P, a.axis_s, a.normal);
          SurfaceFrame f;
          f.n = a.normal;
          f.t1 = a.t1;
          f.t2 = a.t2;
          f.s = a.axis_s;
          f.L_SC = model.body(i).L_SC;
          apply_friction_law(model.ground_friction, a.mu, fp, P, f, a, Wa);
          ground_force_directions(model, fp, P, B, b, Wb);
          expect_same_directions(a, b, Wa, Wb);
        }
    }
  }
}

// The paper's expressions of w_N (NormalForm: the cylinder's (20)-(21) and (25), the ground's
// (32)) are the gap's gradient at the axis point, [n; R^T ((x - r_G) x n)], to rounding.
TEST(ForceDirections, NormalFormsAgreeWithTheAxisPointForm) {
  Model model;
  model.n = 1;
  std::mt19937 rng(15);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  const geometry::LinkShape link{model.link.L_GS, model.link.L_SC};
  double worst = 0.0;
  int n[3] = {0, 0, 0};
  for (int k = 0; k < 2000; ++k) {
    const State s = test::random_state(model, rng);
    const LinkPose P = link_pose(s.q, 0);
    const geometry::VerticalCylinder H{
        Eigen::Vector2d(P.r_G.x() + 0.4 * U(rng), P.r_G.y() + 0.4 * U(rng)), 0.1};
    ContactPoint cs[2] = {geometry::cylinder_contact(P, link, H, 0, 0, 0.0),
                          ground_contact(model, P, 0, U(rng) > 0.0)};
    for (ContactPoint& c : cs) {
      const Vec6 w = force_directions(model, FrictionPoint::SphereCentre, P, c).w_N;
      const Vec6 w_x = point_force_direction(P, c.axis_point, c.normal);
      worst = std::max(worst, (w - w_x).norm());
      EXPECT_NEAR(c.axis_s, P.e_z.dot(c.axis_point - P.r_G), 1e-14);
      ++n[static_cast<int>(c.normal_form)];
    }
  }
  EXPECT_EQ(n[static_cast<int>(NormalForm::AxisPoint)], 0);
  EXPECT_GT(n[static_cast<int>(NormalForm::EndSphere)], 2000);
  EXPECT_GT(n[static_cast<int>(NormalForm::CylinderSide)], 200);
  EXPECT_LT(worst, 1e-14);
}

}  // namespace
}  // namespace snake
