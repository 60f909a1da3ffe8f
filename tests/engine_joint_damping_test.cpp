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
#include "engine/stepper.hpp"
#include "geometry/fcl_detector.hpp"
#include "sim/driver.hpp"
#include "tests/support/scenes.hpp"

namespace snake {
namespace {

using Damping = ControlParams::Damping;
const char* name(Damping d) { return d == Damping::Joint ? "joint" : "body"; }

// The damping law at a velocity, per joint: -K_d times the damped rates of (61)-(62) or of the
// joints (control.damping), and the torques' largest distance from it [N m].
double distance_from_law(const Model& model, const std::vector<LinkPose>& P,
                         const Eigen::VectorXd& u, const JointCommand* torque) {
  double worst = 0.0;
  for (int j = 0; j + 1 < model.n; ++j) {
    const Vec3 w = u.segment<3>(6 * j + 3), wn = u.segment<3>(6 * (j + 1) + 3);
    const JointRates r = joint_rates(P[j], P[j + 1], w, wn);
    const bool joint = model.control.damping == Damping::Joint;
    const double th = -model.control.K_hd * (joint ? r.rate_h : w(1));                      // (61)
    const double tv = joint ? -model.control.K_vd * r.rate_v : model.control.K_vd * wn(0);  // (62)
    worst = std::max({worst, std::abs(torque[j].h - th), std::abs(torque[j].v - tv)});
  }
  return worst;
}

// A 5-link snake with stiff implicit damping alone (K_d dt / Theta_1 = 6.7 at dt 1e-3: explicit
// damping would overshoot), on ground of friction mu.
Model damped_snake(Damping d, double mu) {
  Model model = scenes::straight_snake(mu, 5);
  model.control.K_hp = model.control.K_vp = 0.0;  // the torques are the damping alone
  model.control.K_hd = 300.0;
  model.control.K_vd = 150.0;
  model.control.damping = d;
  model.control.implicit_damping = true;
  return model;
}

// The snake lying straight with alternating yaw and pitch rates (made joint-consistent by the
// step itself) and every link moving at vz [m/s].
State turning(const Model& model, double vz) {
  State s = initial_state(model, StartParams{});
  for (int i = 0; i < model.n; ++i) {
    s.u(6 * i + 2) = vz;
    s.u(6 * i + 4) = (i % 2 ? 1.0 : -1.0) * 2.0;  // about e_y^B: yaw of a flat link
    s.u(6 * i + 3) = (i % 3 ? 0.5 : -0.7);        // about e_x^B: pitch
  }
  return s;
}

// One step of a free chain (no gravity, no ground, no stiffness) turning at joint rates: the
// damping torques the step reports are -K_d times the joint rates of the velocity it ends with
// (the soft rows' law), and that velocity keeps the joints closed (W_J^T u_E = 0).
TEST(JointDamping, ImplicitTorquesAreTheLawAtTheEndVelocity) {
  for (Damping d : {Damping::Body, Damping::Joint}) {
    Model model = damped_snake(d, 0.05);
    model.has_ground = false;
    model.gravity.setZero();
    StepOptions opt;
    State s = turning(model, 0.0);
    Workspace ws(model);
    StepReport rep;
    step(model, opt, opt.dt, nullptr, s, ws, rep);
    Eigen::VectorXd b(4 * (model.n - 1));
    JointSystem at_M;  // the step's W_J (ws.scratch.joints ends factored at q_E by the projection)
    at_M.resize(model);
    at_M.factor(model, ws.out.P_M.data());
    at_M.velocities(ws.out.u_E, b);
    const double worst_gap = b.cwiseAbs().maxCoeff();
    const double worst = distance_from_law(model, ws.out.P_M, ws.out.u_E, rep.joint_torque);
    for (int j = 0; j + 1 < model.n; ++j)  // the test has torques
      EXPECT_GT(std::abs(rep.joint_torque[j].h), 1.0) << name(d) << " joint " << j;
    std::printf("%s: torque vs law at u_E %.2e N m, W_J^T u_E %.2e m/s\n", name(d), worst,
                worst_gap);
    EXPECT_LT(worst, 1e-9) << name(d);
    EXPECT_LT(worst_gap, 1e-12) << name(d);
  }
}

// Links pinned by contacts: a snake lying on ground of friction 1 whose links fall onto it at
// 0.5 m/s while turning, so the step's contact impulses stop them (and change the joint rates).
// The damping torques the step reports are -K_d times the joint rates at u_E to round-off (the
// soft rows W_D^T u_E + Lambda_D / (K_d dt) = 0 with the contact impulses included: the chain
// solver's M_D^-1). The damping at the joint stage alone met the law at u_free,J only: the test
// checks that the two differ here by far more than its tolerance.
TEST(JointDamping, ImplicitTorquesMeetTheLawWithTheContactImpulses) {
  for (Damping d : {Damping::Body, Damping::Joint}) {
    const Model model = damped_snake(d, 1.0);
    StepOptions opt;
    State s = turning(model, -0.5);  // falling onto the ground
    Workspace ws(model);
    StepReport rep;
    step(model, opt, opt.dt, nullptr, s, ws, rep);
    ASSERT_TRUE(rep.converged) << name(d);
    double Lambda_N = 0.0;
    for (std::size_t k = 0; k < ws.out.rows.size(); ++k)
      Lambda_N += ws.out.Lambda(ws.out.rows[k].row);
    const double at_end = distance_from_law(model, ws.out.P_M, ws.out.u_E, rep.joint_torque);
    const double at_free =
        distance_from_law(model, ws.out.P_M, ws.scratch.u_free, rep.joint_torque);
    std::printf(
        "%s, %d contacts, normal impulse %.3f N s: torque vs law at u_E %.2e N m, at u_free,J "
        "%.2e N m\n",
        name(d), static_cast<int>(ws.out.active.size()), Lambda_N, at_end, at_free);
    EXPECT_GE(ws.out.active.size(), 8u) << name(d);
    EXPECT_GT(Lambda_N, 0.1) << name(d);
    EXPECT_LT(at_end, 1e-9) << name(d);
    EXPECT_GT(at_free, 1e-3) << name(d);  // the contacts changed the damped rates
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
  StepOptions opt;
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
// more than 1e-6 m in the last second of 6 s; measured 4.4e-9 m, 0 unconverged steps). The four
// combinations of damping and implicit_damping on this field over 10 s, at three steps:
// docs/measurements.md (with `body` the motion grows, at every dt).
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
  opt.step.dt = dt;
  opt.run.duration = 20.0;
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
    opt.run.duration = 5.0;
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
