// Friction at the contact point (solver.friction_point = contact_point): a straight snake
// sliding broadside on the ground is braked at the touching points, whose friction also spins
// every link about its axis, until the touching points stop slipping: then it rolls, at
// v0 / (1 + Theta_3 / (m L_SC^2)) (angular momentum about the contact line is conserved:
// m v0 L_SC = m v L_SC + Theta_3 v / L_SC), and keeps rolling (no rolling resistance).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine/kinematics.hpp"
#include "engine/stepper.hpp"

namespace snake {
namespace {

TEST(ContactPointFriction, BroadsideSlideTurnsIntoRolling) {
  Model model;
  model.gait.type = GaitParams::Type::None;
  model.ground_friction.mu_T = 0.3;
  StepOptions opt;
  opt.friction_point = FrictionPoint::ContactPoint;
  const double v0 = 0.5;
  StartParams st;
  st.velocity = Vec3(0.0, v0, 0.0);  // across the snake's axis (e_x)
  State s = initial_state(model, st);
  Workspace ws(model);
  StepReport rep;
  long unconverged = 0;
  for (int k = 0; k < 1000; ++k) {
    step(model, opt, opt.dt, nullptr, s, ws, rep);
    unconverged += rep.converged ? 0 : 1;
  }
  const double v_roll =
      v0 / (1.0 + model.link.Theta3 / (model.link.m * model.link.L_SC * model.link.L_SC));
  double vy = 0.0, wx = 0.0, slip = 0.0;
  for (int i = 0; i < model.n; ++i) {
    const Mat3 R = link_pose(s.q, i).R;
    const Vec3 w_I = R * s.u.segment<3>(6 * i + 3);
    vy += s.u(6 * i + 1) / model.n;
    wx += w_I.x() / model.n;
    // the touching point C = S - L_SC e_z moves at v + omega x (-L_SC e_z): (v_y + L_SC omega_x)
    // e_y
    slip = std::max(slip, std::abs(s.u(6 * i + 1) + model.link.L_SC * w_I.x()));
  }
  std::printf(
      "broadside slide: v %.6f m/s (rolling %.6f), omega_x %.4f rad/s (-v / L_SC %.4f), "
      "contact-point slip %.1e m/s, %ld unconverged steps\n",
      vy, v_roll, wx, -vy / model.link.L_SC, slip, unconverged);
  EXPECT_NEAR(vy, v_roll, 1e-4 * v_roll);
  EXPECT_NEAR(wx, -v_roll / model.link.L_SC,
              1e-4 * v_roll / model.link.L_SC);  // rolling towards +y
  EXPECT_LT(slip, 1e-6);
  EXPECT_EQ(unconverged, 0);
}

}  // namespace
}  // namespace snake
