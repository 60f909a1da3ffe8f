// The force laws against their analytic cases: sliding stop distance v0^2/(2 mu g) and no creep
// afterwards, stiction on a slope below atan(mu), sliding with a = g (sin - mu cos) above it,
// a completely inelastic drop, and the PD step response.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/control.hpp"
#include "engine/kinematics.hpp"
#include "engine/runner.hpp"
#include "engine/stepper.hpp"
#include "tests/support/scenes.hpp"

namespace snake {
namespace {

using scenes::straight_snake;

// Steps the model for `t` seconds and returns the final state.
State simulate(const Model& model, StepOptions opt, State s, double t, double* max_pen = nullptr,
               double* max_z_after = nullptr, double t_after = 1e9) {
  Workspace ws(model);
  StepReport rep;
  const long n = std::lround(t / opt.dt);
  for (long k = 0; k < n; ++k) {
    step(model, opt, opt.dt, nullptr, s, ws, rep);
    EXPECT_TRUE(rep.converged) << "step " << k << " residual " << rep.residual;
    if (max_pen) *max_pen = std::max(*max_pen, -rep.min_gap);
    if (max_z_after && s.t > t_after)
      *max_z_after = std::max(*max_z_after, center_of_gravity(model, s.q).z());
  }
  return s;
}

TEST(ContactLaws, SlidingSnakeStopsAfterAnalyticDistanceAndDoesNotCreep) {
  const double mu = 0.3, v0 = 1.0, g = 9.81;
  const Model model = straight_snake(mu);
  StepOptions opt;
  StartParams st;
  st.velocity = Vec3(v0, 0.0, 0.0);  // along the snake's axis
  const State s0 = initial_state(model, st);
  const double t_stop = v0 / (mu * g);
  const State s1 = simulate(model, opt, s0, t_stop + 0.5);
  const double d = center_of_gravity(model, s1.q).x() - center_of_gravity(model, s0.q).x();
  const double d_exact = v0 * v0 / (2.0 * mu * g);
  // Moreau's midpoint scheme integrates the constant deceleration exactly up to the step in
  // which the snake stops; measured: 2.4e-7 m from the exact point (one step's travel would
  // be v0 dt = 1e-3 m).
  EXPECT_NEAR(d, d_exact, 1e-6) << "slide " << d << " m, exact " << d_exact << " m";
  // At rest: no creep over 2 s beyond what the solver tolerance allows (a residual of 1e-10 N s
  // leaves slip velocities of order 1e-10 m/s); at tolerance 1e-14 it is gone.
  const State s2 = simulate(model, opt, s1, 2.0);
  const double creep = (center_of_gravity(model, s2.q) - center_of_gravity(model, s1.q)).norm();
  EXPECT_LT(creep, 1e-9) << "creep " << creep << " m";
  opt.tolerance = 1e-14;
  const State s3 = simulate(model, opt, s2, 2.0);
  const double creep_tight =
      (center_of_gravity(model, s3.q) - center_of_gravity(model, s2.q)).norm();
  std::printf(
      "slide %.6f m (exact %.6f m); creep over 2 s %.2e m at tol 1e-10, %.2e m at tol 1e-14\n", d,
      d_exact, creep, creep_tight);
  EXPECT_LT(creep_tight, 1e-12) << "creep " << creep_tight << " m";
  EXPECT_LT(s3.u.cwiseAbs().maxCoeff(), 1e-12);
}

Vec3 tilted_gravity(double deg) {
  const double a = deg * M_PI / 180.0;
  return Vec3(-9.81 * std::sin(a), 0.0, -9.81 * std::cos(a));  // the slope falls towards -x
}

TEST(ContactLaws, StictionOnSlopeBelowFrictionAngle) {
  Model model = straight_snake(0.05);  // atan(0.05) = 2.86 deg
  model.gravity = tilted_gravity(2.0);
  StepOptions opt;
  const State s0 = initial_state(model, StartParams{});
  const State s1 = simulate(model, opt, s0, 4.0);
  const double creep = (center_of_gravity(model, s1.q) - center_of_gravity(model, s0.q)).norm();
  EXPECT_LT(creep, 1e-9) << "creep on the 2 degree slope over 4 s: " << creep << " m";
  opt.tolerance = 1e-14;
  const State s2 = simulate(model, opt, s0, 4.0);
  const double creep_tight =
      (center_of_gravity(model, s2.q) - center_of_gravity(model, s0.q)).norm();
  std::printf("creep on the 2 degree slope over 4 s: %.2e m at tol 1e-10, %.2e m at tol 1e-14\n",
              creep, creep_tight);
  EXPECT_LT(creep_tight, 1e-12);
}

TEST(ContactLaws, SlidingOnSlopeAboveFrictionAngle) {
  const double mu = 0.05, deg = 5.0, g = 9.81;
  Model model = straight_snake(mu);
  model.gravity = tilted_gravity(deg);
  StepOptions opt;
  const State s0 = initial_state(model, StartParams{});
  const double T = 2.0;
  const State s1 = simulate(model, opt, s0, T);
  const double a = g * (std::sin(deg * M_PI / 180) - mu * std::cos(deg * M_PI / 180));
  const double x = center_of_gravity(model, s0.q).x() - center_of_gravity(model, s1.q).x();
  EXPECT_NEAR(x, 0.5 * a * T * T, 1e-3 * 0.5 * a * T * T) << "slid " << x << " m";
  EXPECT_NEAR(-s1.u(0), a * T, 1e-3 * a * T);
}

// A straight snake dropped flat from 0.1 m and run for 1 s.
struct Drop {
  State end;
  double t_land = std::sqrt(2.0 * 0.1 / 9.81);  // time of the landing [s]
  double penetration = 0.0;                     // deepest over the run [m]
  double z_max_after = -1.0;                    // highest CG two steps after the landing [m]
};
Drop drop(const Model& model, const StepOptions& opt) {
  StartParams st;
  st.height = 0.1;
  Drop d;
  d.end = simulate(model, opt, initial_state(model, st), 1.0, &d.penetration, &d.z_max_after,
                   d.t_land + 2 * opt.dt);
  return d;
}

TEST(ContactLaws, DropLandsWithoutBounce) {
  const Model model = straight_snake(0.05);
  StepOptions opt;
  opt.predictive_contacts = false;  // the paper's midpoint activation
  const Drop d = drop(model, opt);
  // Completely inelastic (57): after the impact the snake stays on the ground.
  EXPECT_LT(d.z_max_after, model.link.L_SC + 1e-9) << "bounced to " << d.z_max_after;
  EXPECT_LT(std::abs(d.end.u(2)), 1e-12);
  EXPECT_LT(d.penetration, 9.81 * d.t_land * opt.dt) << "penetration " << d.penetration << " m";
}

TEST(ContactLaws, DropWithPredictiveContactsLandsTouching) {
  // Beyond the paper: the approach is stopped exactly at g = 0 instead of up to v dt deep
  // (measured with the paper's activation: 1.0e-3 m, where v dt / 2 is 7.0e-4 m).
  const Model model = straight_snake(0.05);
  StepOptions opt;
  opt.predictive_contacts = true;
  const Drop d = drop(model, opt);
  EXPECT_LT(d.z_max_after, model.link.L_SC + 1e-9) << "bounced to " << d.z_max_after;
  EXPECT_LT(std::abs(d.end.u(2)), 1e-12);
  EXPECT_LT(d.penetration, 1e-9) << "penetration " << d.penetration
                                 << " m (paper activation: up to " << 9.81 * d.t_land * opt.dt
                                 << " m)";
  EXPECT_NEAR(center_of_gravity(model, d.end.q).z(), model.link.L_SC, 1e-9);
}

TEST(Control, OneJointStepResponseSettlesOnReference) {
  Model model;
  model.n = 2;
  model.has_ground = false;
  model.gravity.setZero();
  model.gait.A_h = 0.0;
  model.gait.psi_h = 0.3;  // alpha_h,r = psi_h = 0.3 rad (eq. 63 with A_h = 0)
  StepOptions opt;
  const State s0 = initial_state(model, StartParams{});
  const State s1 = simulate(model, opt, s0, 5.0);
  const JointAngles a = joint_angles(link_pose(s1.q, 0).R, link_pose(s1.q, 1).R);
  EXPECT_NEAR(a.alpha_h, 0.3, 1e-4);
  EXPECT_NEAR(a.alpha_v, 0.0, 1e-9);
  // It moved there (not stuck at 0), and with the sign of (61) it is stable.
  const State s_early = simulate(model, opt, s0, 0.05);
  const JointAngles a0 = joint_angles(link_pose(s_early.q, 0).R, link_pose(s_early.q, 1).R);
  EXPECT_GT(a0.alpha_h, 0.0);
}

}  // namespace
}  // namespace snake
