// The control seam (engine/controller.hpp): a plugged-in controller is asked once per step at
// the midpoint, its references are tracked by the PD law in both planes, a torque controller
// that computes the PD law itself reproduces the built-in path, and the gaits' references.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "engine/control.hpp"
#include "engine/controller.hpp"
#include "engine/gait.hpp"
#include "engine/kinematics.hpp"
#include "engine/runner.hpp"
#include "engine/stepper.hpp"

namespace snake {
namespace {

constexpr double kDeg = M_PI / 180.0;

// check: every step converged (the sidewinding comparisons below compare two runs step by
// step, converged or not: with mu = 0.3 and lifting links some steps end above tolerance).
State simulate(const Model& model, const StepOptions& opt, State s, double t, Controller* c,
               bool check = true) {
  Workspace ws(model);
  StepReport rep;
  const long n = std::lround(t / opt.dt);
  for (long k = 0; k < n; ++k) {
    step(model, opt, opt.dt, nullptr, s, ws, rep, {c});
    if (check) {
      EXPECT_TRUE(rep.converged);
    }
  }
  return s;
}

struct Hold : Controller {
  double h = 0.3, v = -0.2;
  std::vector<double> times;  // t of every call
  void command(const ControlInput& in, JointCommand* out) override {
    if (times.size() < times.capacity()) times.push_back(in.t);
    for (int j = 0; j + 1 < in.model.n; ++j) out[j] = JointCommand{h, v};
  }
};

TEST(Controller, PluggedReferencesAreTrackedInBothPlanesAtTheMidpoint) {
  Model model;
  model.n = 3;
  model.has_ground = false;
  model.gravity.setZero();
  StepOptions opt;
  Hold hold;
  hold.times.reserve(10);
  const State s1 = simulate(model, opt, initial_state(model, StartParams{}), 5.0, &hold);
  for (int j = 0; j < 2; ++j) {
    const JointAngles a = joint_angles(link_pose(s1.q, j).R, link_pose(s1.q, j + 1).R);
    EXPECT_NEAR(a.alpha_h, 0.3, 1e-4) << "joint " << j;
    EXPECT_NEAR(a.alpha_v, -0.2, 1e-4) << "joint " << j;
  }
  ASSERT_EQ(hold.times.size(), 10u);
  for (std::size_t k = 0; k < hold.times.size(); ++k)
    EXPECT_NEAR(hold.times[k], (k + 0.5) * opt.dt, 1e-15);
}

// The PD law (61)-(62) of the built-in gait, written as a torque controller.
struct PdAsTorques : Controller {
  Kind kind() const override { return Kind::Torques; }
  void command(const ControlInput& in, JointCommand* out) override {
    for (int j = 0; j + 1 < in.model.n; ++j) {
      const JointReference r = gait_reference(in.model.gait, in.model.n - 1, j, in.t);
      const JointTorques tq =
          pd_torques(in.model.control, in.P[j], in.P[j + 1], in.u.segment<3>(6 * j + 3),
                     in.u.segment<3>(6 * j + 9), JointCommand{r.alpha_h, r.alpha_v});
      out[j] = JointCommand{tq.tau_h, tq.tau_v};
    }
  }
};

TEST(Controller, TorqueControllerReproducesTheBuiltInGait) {
  Model model;  // the paper's snake, sidewinding in free space for 1 s (no contacts)
  model.gait.type = GaitParams::Type::Sidewinding;
  model.gait.A_v = 15.0 * kDeg;
  model.gait.phi_v = 90.0 * kDeg;
  model.has_ground = false;
  model.gravity.setZero();
  StepOptions opt;
  const State s0 = initial_state(model, StartParams{});
  PdAsTorques pd;
  const State a = simulate(model, opt, s0, 1.0, nullptr, false);
  const State b = simulate(model, opt, s0, 1.0, &pd, false);
  EXPECT_LT((a.q - b.q).cwiseAbs().maxCoeff(), 1e-12);
  // and the vertical wave acts: the joints bend out of the plane
  double lift = 0.0;
  for (int j = 0; j + 1 < model.n; ++j)
    lift = std::max(lift,
                    std::abs(joint_angles(link_pose(a.q, j).R, link_pose(a.q, j + 1).R).alpha_v));
  EXPECT_GT(lift, 0.1);
}

TEST(Controller, StepReportsTheCommandsAndTorques) {
  Model model;
  model.n = 3;
  model.has_ground = false;
  model.gravity.setZero();
  StepOptions opt;
  Hold hold;
  Workspace ws(model);
  State s = initial_state(model, StartParams{});
  StepReport rep;
  step(model, opt, opt.dt, nullptr, s, ws, rep, {&hold});
  ASSERT_NE(rep.joint_command, nullptr);
  ASSERT_NE(rep.joint_torque, nullptr);
  EXPECT_EQ(rep.command_kind, Controller::Kind::References);
  EXPECT_DOUBLE_EQ(rep.joint_command[1].h, 0.3);
  EXPECT_DOUBLE_EQ(rep.joint_command[1].v, -0.2);
  // Straight and at rest at the midpoint: tau = K_p (0 - ref).
  EXPECT_NEAR(rep.joint_torque[0].h, -model.control.K_hp * 0.3, 1e-9);
  EXPECT_NEAR(rep.joint_torque[0].v, model.control.K_vp * 0.2, 1e-9);
}

TEST(Gait, SerpenoidWavesInBothPlanes) {
  GaitParams g;
  g.type = GaitParams::Type::Sidewinding;
  g.A_h = 30 * kDeg;
  g.omega_h = 60 * kDeg;
  g.delta_h = 50 * kDeg;
  g.psi_h = 2 * kDeg;
  g.A_v = 10 * kDeg;
  g.omega_v = 120 * kDeg;
  g.delta_v = 40 * kDeg;
  g.psi_v = -3 * kDeg;
  g.phi_v = 90 * kDeg;
  const double t = 0.7;
  for (int i = 0; i < 4; ++i) {
    const JointReference r = gait_reference(g, 10, i, t);
    EXPECT_NEAR(r.alpha_h, g.A_h * std::sin(g.omega_h * t + i * g.delta_h) + g.psi_h, 1e-15);
    EXPECT_NEAR(r.alpha_v, g.A_v * std::sin(g.omega_v * t + i * g.delta_v + g.phi_v) + g.psi_v,
                1e-15);
  }
  g.type = GaitParams::Type::LateralUndulation;  // A_v = 0 whatever the vertical fields say
  EXPECT_EQ(gait_reference(g, 10, 3, t).alpha_v, 0.0);
  g.type = GaitParams::Type::None;
  EXPECT_EQ(gait_reference(g, 10, 3, t).alpha_h, 0.0);
  EXPECT_EQ(gait_reference(g, 10, 3, t).alpha_v, 0.0);
}

TEST(Gait, ReferenceTableInterpolatesAndHoldsTheEnds) {
  GaitParams g;
  g.type = GaitParams::Type::Reference;
  g.table_t = {0.0, 1.0, 3.0};
  // 2 joints: h1 h2 v1 v2 per row
  g.table_values = {0.0, 1.0, 2.0, 3.0, /**/ 1.0, 1.0, 0.0, -1.0, /**/ 3.0, 0.0, 0.0, 1.0};
  EXPECT_NEAR(gait_reference(g, 2, 0, 0.5).alpha_h, 0.5, 1e-15);
  EXPECT_NEAR(gait_reference(g, 2, 1, 0.5).alpha_v, 1.0, 1e-15);
  EXPECT_NEAR(gait_reference(g, 2, 0, 2.0).alpha_h, 2.0, 1e-15);
  EXPECT_NEAR(gait_reference(g, 2, 1, 2.0).alpha_v, 0.0, 1e-15);
  EXPECT_EQ(gait_reference(g, 2, 0, 10.0).alpha_h, 3.0);  // the last row held
  EXPECT_EQ(gait_reference(g, 2, 1, 10.0).alpha_v, 1.0);
  EXPECT_EQ(gait_reference(g, 2, 1, -1.0).alpha_h, 1.0);  // before the first: the first
}

TEST(Gait, ReferenceTableSampledFromSidewindingReplaysIt) {
  Model model;  // in free space (no contacts)
  model.has_ground = false;
  model.gravity.setZero();
  model.gait.type = GaitParams::Type::Sidewinding;
  model.gait.A_v = 15.0 * kDeg;
  model.gait.phi_v = 90.0 * kDeg;
  Model replay = model;
  replay.gait.type = GaitParams::Type::Reference;
  const int nj = model.n - 1;
  for (int k = 0; k <= 1000; ++k) {  // every 1 ms over 1 s, at the steps' midpoints
    const double t = (k + 0.5) * 1e-3;
    replay.gait.table_t.push_back(t);
    for (int j = 0; j < nj; ++j) replay.gait.table_values.push_back(alpha_h_ref(model.gait, j, t));
    for (int j = 0; j < nj; ++j) replay.gait.table_values.push_back(alpha_v_ref(model.gait, j, t));
  }
  StepOptions opt;
  const State s0 = initial_state(model, StartParams{});
  const State a = simulate(model, opt, s0, 1.0, nullptr, false);
  const State b = simulate(replay, opt, s0, 1.0, nullptr, false);
  EXPECT_LT((a.q - b.q).cwiseAbs().maxCoeff(), 1e-10);
}

}  // namespace
}  // namespace snake
