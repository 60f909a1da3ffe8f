// The end point's joint projection (project_joints, engine/joint_projection.cpp): a chain bent in
// 3D whose joints are pulled apart by a step's drift (~1e-7 m, and 100 times that) comes back
// onto g_J = 0, translational and twist gaps alike, with its centre of gravity where it was (the
// mass-weighted displacement M^-1 W_J lambda moves no mass centre: its translational rows are
// +-I), and P_E holds the poses of the result.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "engine/contact.hpp"
#include "engine/joint_system.hpp"
#include "engine/joints.hpp"
#include "engine/kinematics.hpp"
#include "engine/stepper.hpp"
#include "geometry/fcl_detector.hpp"
#include "scene/scene.hpp"

namespace snake {
namespace {

// A chain of n links along e_x, bent by random joint angles (up to 0.6 rad about e_y and 0.3
// about e_x), every joint closed; then every position and orientation perturbed by `drift`.
Eigen::VectorXd bent_chain(const Model& model, double drift, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  Eigen::VectorXd q(7 * model.n);
  Mat3 R = Mat3::Identity();
  Vec3 front = Vec3::Zero();  // the joint point ahead of the previous link
  for (int i = 0; i < model.n; ++i) {
    if (i > 0)
      R = R * Eigen::AngleAxisd(0.6 * U(rng), Vec3::UnitY()).toRotationMatrix() *
          Eigen::AngleAxisd(0.3 * U(rng), Vec3::UnitX()).toRotationMatrix();
    const double h = 0.5 * model.body(i).L;
    const Vec3 r = front + h * R.col(2);
    front = r + h * R.col(2);
    q.segment<3>(7 * i) = r + drift * Vec3(U(rng), U(rng), U(rng));
    const Vec4 p = euler_parameters(R);
    q.segment<4>(7 * i + 3) = (p + drift * Vec4(U(rng), U(rng), U(rng), U(rng))).normalized();
  }
  return q;
}

struct Gaps {
  double translational = 0.0, twist = 0.0;
};

Gaps gaps_of(const Model& model, const Eigen::VectorXd& q) {
  Gaps g;
  for (int i = 0; i + 1 < model.n; ++i) {
    const Vec4 gi = joint_gaps(model, i, link_pose(q, i), link_pose(q, i + 1));
    g.translational = std::max(g.translational, gi.head<3>().norm());
    g.twist = std::max(g.twist, std::abs(gi(3)));
  }
  return g;
}

Model tapered(int n) {
  Model m;
  m.n = n;
  for (int i = 0; i < n; ++i) {
    LinkBody b;
    b.L = 0.269 * (0.6 + 0.05 * i);
    b.L_GS = 0.5 * b.L - 0.03;
    b.m = 3.0 + 0.5 * i;
    b.Theta1 = 0.030 + 0.002 * i;
    b.Theta3 = 0.004 + 0.0002 * i;
    m.bodies.push_back(b);
  }
  return m;
}

// An 11-link chain: the default uniform links, or tapered ones.
Model eleven_links(bool uniform) {
  if (!uniform) return tapered(11);
  Model m;
  m.n = 11;
  return m;
}

TEST(JointProjection, ClosesEveryGapAndKeepsTheCentreOfGravity) {
  for (const bool uniform : {true, false})
    for (const double drift : {1e-7, 1e-5}) {
      const Model model = eleven_links(uniform);
      Workspace ws(model);
      double worst_t = 0.0, worst_phi = 0.0, worst_cg = 0.0, worst_move = 0.0;
      for (unsigned seed = 1; seed <= 20; ++seed) {
        Eigen::VectorXd q = bent_chain(model, drift, seed);
        const Eigen::VectorXd q0 = q;
        const Gaps before = gaps_of(model, q);
        ASSERT_GT(before.translational, 0.1 * drift);
        const double reported = project_joints(model, 3, q, ws.out.P_E, ws.scratch);
        const Gaps after = gaps_of(model, q);
        EXPECT_EQ(reported, max_joint_gap(model, ws.out.P_E.data()));
        for (int i = 0; i < model.n; ++i) {
          const LinkPose P = link_pose(q, i);  // P_E holds the poses of the result
          EXPECT_EQ(ws.out.P_E[i].r_G, P.r_G);
          EXPECT_EQ(ws.out.P_E[i].R, P.R);
          worst_move = std::max(worst_move, (q - q0).segment<3>(7 * i).norm());
        }
        worst_t = std::max(worst_t, after.translational);
        worst_phi = std::max(worst_phi, after.twist);
        worst_cg =
            std::max(worst_cg, (center_of_gravity(model, q) - center_of_gravity(model, q0)).norm());
      }
      std::printf(
          "%s, drift %.0e: gaps after %.1e m, twist %.1e, CG moved %.1e m, "
          "links moved up to %.1e m\n",
          uniform ? "uniform" : "tapered", drift, worst_t, worst_phi, worst_cg, worst_move);
      // The iterations stop below 1e-12 m (the scheme's bound). Measured: gaps 8e-14 m (one
      // iteration at drift 1e-7, two at 1e-5), twists 3.7e-13 and 7.3e-13, the CG within
      // 5e-16 m, links moved 1.4 drift.
      EXPECT_LT(worst_t, 1e-12);
      EXPECT_LT(worst_phi, 2e-12);
      EXPECT_LT(worst_cg, 3e-15);
      EXPECT_LT(worst_move, 3.0 * drift);
    }
}

// One iteration is, bit for bit, the factor at the poses, the solve for -g_J, add_impulse into a
// zero 6n vector and displace (the projection sums each link's displacement and applies it in
// one sweep: the same sums in the same order), and P_E holds the poses of the result.
TEST(JointProjection, OneIterationIsFactorSolveAddImpulseAndDisplaceBitForBit) {
  for (const bool uniform : {true, false}) {
    const Model model = eleven_links(uniform);
    Workspace ws(model);
    JointSystem joints;
    joints.resize(model);
    std::vector<LinkPose> P(static_cast<std::size_t>(model.n));
    Eigen::VectorXd rhs(4 * (model.n - 1)), delta(6 * model.n);
    for (unsigned seed = 1; seed <= 5; ++seed) {
      Eigen::VectorXd q = bent_chain(model, 1e-5, seed);
      Eigen::VectorXd q_ref = q;
      project_joints(model, 1, q, ws.out.P_E, ws.scratch);
      link_poses(model, q_ref, P.data());
      for (int i = 0; i + 1 < model.n; ++i)
        rhs.segment<4>(4 * i) = -joint_gaps(model, i, P[i], P[i + 1]);
      joints.factor(model, P.data());
      joints.solve(rhs);
      delta.setZero();
      joints.add_impulse(rhs, delta);
      displace(model, q_ref, delta);
      EXPECT_EQ(q, q_ref) << (uniform ? "uniform" : "tapered") << ", seed " << seed;
      link_poses(model, q_ref, P.data());
      for (int i = 0; i < model.n; ++i) EXPECT_EQ(ws.out.P_E[i].R, P[i].R);
    }
  }
}

// A chain closed to rounding is left alone (the iterations stop below 1e-12 m).
TEST(JointProjection, AClosedChainStaysWhereItIs) {
  Model model;
  model.n = 6;
  Workspace ws(model);
  Eigen::VectorXd q = bent_chain(model, 0.0, 3);
  const Eigen::VectorXd q0 = q;
  const double reported = project_joints(model, 3, q, ws.out.P_E, ws.scratch);
  EXPECT_LT(reported, 1e-14);
  EXPECT_EQ(q, q0);
}

// Every step of the paper scene and of the 3-D sidewinding gait ends with every joint gap below
// 1e-12 m (the projection's stop), and the gap reported is the one at the poses left in P_E.
// Measured over 5 s: 9.96e-13 m (paper), 9.98e-13 m (sidewinding): some steps stop just below it.
TEST(JointProjection, SceneStepsEndWithEveryJointGapBelow1e12) {
  for (const char* name : {"paper.json", "sidewinding.json"}) {
    io::SceneLoad l = io::load_scene(std::string(SNAKESIM_ASSETS) + "/scenes/" + name);
    ASSERT_TRUE(l.ok) << name;
    const Model& model = l.scene.model;
    const StepOptions& opt = l.scene.options.step;
    ASSERT_TRUE(opt.joint_projection);
    geometry::FclDetector det(contact_world(model));
    State s = initial_state(model, l.scene.start);
    Workspace ws(model);
    StepReport rep;
    double worst = 0.0;
    int above = 0;
    for (int k = 0; k < 5000; ++k) {
      step(model, opt, opt.dt, &det, s, ws, rep);
      ASSERT_EQ(rep.joint_gap, max_joint_gap(model, ws.out.P_E.data())) << name << " step " << k;
      worst = std::max(worst, rep.joint_gap);
      above += rep.joint_gap >= 1e-12 ? 1 : 0;
    }
    std::printf("%s: largest joint gap at a step end over 5 s %.2e m\n", name, worst);
    EXPECT_EQ(above, 0) << name;
    EXPECT_LT(worst, 1e-12) << name;
  }
}

}  // namespace
}  // namespace snake
