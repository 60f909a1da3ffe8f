// PD damping of the joints (engine/joint_damping.hpp, ControlParams::damping and
// implicit_damping): the implicit soft rows give exactly the damping law at the velocity they
// leave; a passive snake on bumps comes to rest with joint rates and implicit damping (and which
// of the two causes keeps it moving otherwise); the anisotropic gait at dt 4e-3 keeps its dt 1e-3
// progress; the energy ledger closes with the damping torques in it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <vector>

#include "engine/contact.hpp"
#include "engine/control.hpp"
#include "engine/kinematics.hpp"
#include "engine/ledger.hpp"
#include "engine/runner.hpp"
#include "engine/stepper.hpp"
#include "geometry/fcl_detector.hpp"
#include "tests/support/scenes.hpp"

namespace snake {
namespace {

using Damping = ControlParams::Damping;
const char* name(Damping d) { return d == Damping::Joint ? "joint" : "body"; }

// One step of a free chain (no gravity, no ground, no stiffness) turning at joint rates: the
// damping torques the step reports are -K_d times the joint rates of the velocity it ends with
// (the soft rows' law), and that velocity keeps the joints closed (W_J^T u_E = 0).
TEST(JointDamping, ImplicitTorquesAreTheLawAtTheEndVelocity) {
  for (Damping d : {Damping::Body, Damping::Joint}) {
    Model model = scenes::straight_snake(0.05, 5);
    model.has_ground = false;
    model.gravity.setZero();
    model.control.K_hp = model.control.K_vp = 0.0;
    model.control.K_hd = 300.0;  // K_d dt / Theta_1 = 6.7 at dt 1e-3: explicit would overshoot
    model.control.K_vd = 150.0;
    model.control.damping = d;
    model.control.implicit_damping = true;
    Options opt;
    State s = initial_state(model, StartParams{});
    // Alternating yaw and pitch rates, made joint-consistent below by the step itself.
    for (int i = 0; i < model.n; ++i) {
      s.u(6 * i + 4) = (i % 2 ? 1.0 : -1.0) * 2.0;  // about e_y^B: yaw of a flat link
      s.u(6 * i + 3) = (i % 3 ? 0.5 : -0.7);        // about e_x^B: pitch
    }
    Workspace ws(model);
    StepReport rep;
    step(model, opt, opt.dt, nullptr, s, ws, rep);
    double worst = 0.0, worst_gap = 0.0;
    Eigen::VectorXd b(4 * (model.n - 1));
    JointSystem at_M;  // the step's W_J (ws.scratch.joints ends factored at q_E by the projection)
    at_M.resize(model);
    at_M.factor(model, ws.out.P_M.data());
    at_M.velocities(ws.out.u_E, b);
    worst_gap = b.cwiseAbs().maxCoeff();
    for (int j = 0; j + 1 < model.n; ++j) {
      const LinkPose& P = ws.out.P_M[j];
      const LinkPose& Pn = ws.out.P_M[j + 1];
      const Vec3 w = ws.out.u_E.segment<3>(6 * j + 3), wn = ws.out.u_E.segment<3>(6 * (j + 1) + 3);
      const JointRates r = joint_rates(P, Pn, w, wn);
      double th, tv;
      if (d == Damping::Joint) {
        th = -model.control.K_hd * r.rate_h;
        tv = -model.control.K_vd * r.rate_v;
      } else {
        th = -model.control.K_hd * w(1);  // (61)
        tv = model.control.K_vd * wn(0);  // (62)
      }
      worst = std::max(
          {worst, std::abs(rep.joint_torque[j].h - th), std::abs(rep.joint_torque[j].v - tv)});
      EXPECT_GT(std::abs(th), 1.0) << name(d) << " joint " << j;  // the test has torques
    }
    std::printf("%s: torque vs law at u_E %.2e N m, W_J^T u_E %.2e m/s\n", name(d), worst,
                worst_gap);
    EXPECT_LT(worst, 1e-9) << name(d);
    EXPECT_LT(worst_gap, 1e-12) << name(d);
  }
}

// The largest distance any link's centre of gravity moves from where it was at t = T - 1 during
// the last second of a T s run of a passive snake (gait none) dropped onto smooth bumps.
struct BumpsRun {
  double last_second_motion = 0.0;  // [m]
  double kinetic_end = 0.0;         // [J]
  long unconverged = 0;
};

BumpsRun passive_on_bumps(Damping d, bool implicit, double T) {
  Model model = scenes::straight_snake(0.05, 11);
  model.has_ground = false;
  model.control.damping = d;
  model.control.implicit_damping = implicit;
  model.terrain.push_back(scenes::bump_field());  // 1 cm bumps, friction 0.5
  StartParams start;
  start.height = 0.02;
  Options opt;
  State s = initial_state(model, start);
  geometry::FclDetector det(contact_world(model));
  Workspace ws(model);
  StepReport rep;
  BumpsRun out;
  const long steps = std::lround(T / opt.dt), mark = std::lround((T - 1.0) / opt.dt);
  Eigen::VectorXd q_mark;
  for (long k = 0; k < steps; ++k) {
    step(model, opt, opt.dt, &det, s, ws, rep);
    if (!rep.converged) ++out.unconverged;
    if (k + 1 == mark) q_mark = s.q;
    if (k + 1 > mark)
      for (int i = 0; i < model.n; ++i)
        out.last_second_motion = std::max(
            out.last_second_motion, (s.q.segment<3>(7 * i) - q_mark.segment<3>(7 * i)).norm());
  }
  for (int i = 0; i < model.n; ++i)
    out.kinetic_end += 0.5 * model.body(i).m * s.u.segment<3>(6 * i).squaredNorm();
  return out;
}

// The test: with joint rates and implicit damping the snake comes to rest (no link moves
// more than 1e-6 m in the last second of 6 s; measured 1.5e-9 m, 0 unconverged steps). Measured
// on this field before the friction-law seam (README, "Joint damping"): body explicit 4.9e-10 m,
// body implicit 2.6e-9 m, joint explicit 2.0e-6 m, joint implicit 3.6e-8 m.
TEST(JointDamping, PassiveSnakeOnBumpsComesToRest) {
  const BumpsRun rest = passive_on_bumps(Damping::Joint, true, 6.0);
  std::printf("bumps, joint + implicit: last second %.3e m, kinetic %.3e J, unconverged %ld\n",
              rest.last_second_motion, rest.kinetic_end, rest.unconverged);
  EXPECT_LT(rest.last_second_motion, 1e-6);
  EXPECT_LT(rest.kinetic_end, 1e-9);
}

// CG progress along x of the paper's gait on anisotropic open ground (along 0.05, across 0.5)
// after 20 s at step dt.
double anisotropic_progress(Damping d, bool implicit, double dt, bool* completed) {
  Model model = scenes::straight_snake(0.05, 11);
  model.gait = GaitParams{};  // the paper's lateral undulation
  model.ground_friction.kind = FrictionLaw::Kind::Anisotropic;
  model.ground_friction.mu_along = 0.05;
  model.ground_friction.mu_across = 0.5;
  model.control.damping = d;
  model.control.implicit_damping = implicit;
  Options opt;
  opt.dt = dt;
  opt.duration = 20.0;
  State s = initial_state(model, StartParams{});
  const Vec3 c0 = center_of_gravity(model, s.q);
  const RunResult r = run(model, opt, s, nullptr, {});
  *completed = r.reason == StopReason::Completed && r.unconverged_steps == 0;
  return center_of_gravity(model, s.q).x() - c0.x();
}

TEST(JointDamping, ImplicitDampingKeepsProgressAtFourTimesTheStep) {
  for (Damping d : {Damping::Body, Damping::Joint}) {
    bool ok1 = false, ok4 = false;
    const double p1 = anisotropic_progress(d, true, 1e-3, &ok1);
    const double p4 = anisotropic_progress(d, true, 4e-3, &ok4);
    std::printf("anisotropic gait, %s + implicit: progress %.4f m at dt 1e-3, %.4f m at 4e-3\n",
                name(d), p1, p4);
    EXPECT_TRUE(ok1 && ok4) << name(d);
    EXPECT_GT(p1, 1.0) << name(d);
    EXPECT_NEAR(p4 / p1, 1.0, 0.05) << name(d);
  }
  // Measured, not asserted: the paper's explicit damping at the same step.
  bool ok = false;
  const double p_explicit = anisotropic_progress(Damping::Body, false, 4e-3, &ok);
  std::printf("anisotropic gait, body explicit at dt 4e-3: progress %.4f m, %s\n", p_explicit,
              ok ? "completed" : "stopped or unconverged");
}

// The energy ledger with implicit damping: the damping torques are in the step's joint torques,
// so actuator_work holds their work and the balance closes as tightly as with the paper's
// explicit damping (the anisotropic gait, 5 s).
TEST(JointDamping, LedgerClosesWithImplicitDamping) {
  double err_explicit = 0.0;
  for (int c = 0; c < 3; ++c) {
    Model model = scenes::straight_snake(0.05, 11);
    model.gait = GaitParams{};
    model.control.damping = c == 2 ? Damping::Joint : Damping::Body;
    model.control.implicit_damping = c > 0;
    Options opt;
    opt.duration = 5.0;
    State s = initial_state(model, StartParams{});
    LedgerTotals totals;
    const RunResult r = run(model, opt, s, nullptr, {&totals});
    ASSERT_EQ(r.reason, StopReason::Completed);
    std::printf("ledger, %s%s: max |balance error| %.4g J, actuator work %.4g J, energy %.4g J\n",
                name(model.control.damping), c > 0 ? " + implicit" : " explicit",
                totals.max_balance_error, totals.actuator_work, totals.actuator_energy);
    if (c == 0) {
      err_explicit = totals.max_balance_error;
    } else {
      EXPECT_LT(totals.max_balance_error, 0.05 * totals.actuator_energy);
      EXPECT_LT(totals.max_balance_error, 3.0 * err_explicit + 1e-3);
    }
  }
}

}  // namespace
}  // namespace snake
