// Penetration recovery creates no energy (issue 12): predictive contacts remove an existing
// penetration g by acting on gamma_N + g / dt, which alone would throw a link found 5 mm deep
// out at 5 m/s; StepOptions::max_correction_speed bounds that separating speed. The state is set
// through the C++ API (a scene file cannot start inside the ground): a snake started 5 mm and
// 2 cm inside the ground and inside a cylinder leaves with at most 1/2 M v_max^2 of kinetic
// energy; a coarse-step impact (dt = 1e-2 at 3 m/s into a cylinder and into a box corner) ends
// with no more kinetic energy than before it.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "engine/contact.hpp"
#include "engine/dynamics.hpp"
#include "engine/kinematics.hpp"
#include "engine/stepper.hpp"
#include "geometry/fcl_detector.hpp"
#include "tests/support/scenes.hpp"

namespace snake {
namespace {

double kinetic_energy(const Model& m, const State& s) {
  double e = 0.0;
  for (int i = 0; i < m.n; ++i) {
    const Vec3 v = s.u.segment<3>(6 * i), w = s.u.segment<3>(6 * i + 3);
    e += 0.5 * m.link.m * v.squaredNorm() +
         0.5 * (m.link.Theta1 * (w.x() * w.x() + w.y() * w.y()) + m.link.Theta3 * w.z() * w.z());
  }
  return e;
}

struct Recovery {
  double ke_max = 0.0;     // largest kinetic energy over the run [J]
  double ke_end = 0.0;     // at the end [J]
  double depth_end = 0.0;  // remaining penetration at the end (-min gap, 0 if none) [m]
  long unconverged = 0;
};

Recovery run(const Model& model, const StepOptions& opt, State s, double t) {
  std::unique_ptr<geometry::FclDetector> det;
  if (!model.obstacles.empty()) det = std::make_unique<geometry::FclDetector>(contact_world(model));
  Workspace ws(model);
  StepReport rep;
  Recovery r;
  const long n = std::lround(t / opt.dt);
  for (long k = 0; k < n; ++k) {
    step(model, opt, opt.dt, det.get(), s, ws, rep);
    r.unconverged += rep.converged ? 0 : 1;
    r.ke_max = std::max(r.ke_max, kinetic_energy(model, s));
  }
  r.ke_end = kinetic_energy(model, s);
  r.depth_end = std::max(0.0, -rep.min_gap);
  return r;
}

Model straight() { return scenes::straight_snake(); }

TEST(PenetrationRecovery, SnakeInsideTheGroundLeavesSlowly) {
  for (const double depth : {0.005, 0.02}) {
    const Model model = straight();
    StepOptions opt;
    StartParams st;
    st.height = -depth;  // every sphere `depth` inside the ground
    const Recovery r = run(model, opt, initial_state(model, st), 1.0);
    const double bound =
        0.5 * model.n * model.link.m * opt.max_correction_speed * opt.max_correction_speed;
    std::printf(
        "%.0f mm inside the ground: kinetic energy max %.4f J (bound %.4f J; uncapped "
        "%.0f J), end %.2e J, depth left %.1e m\n",
        1e3 * depth, r.ke_max, bound, 0.5 * model.n * model.link.m * std::pow(depth / opt.dt, 2),
        r.ke_end, r.depth_end);
    EXPECT_EQ(r.unconverged, 0);
    EXPECT_LE(r.ke_max, 1.01 * bound);
    EXPECT_LT(r.ke_end, 1e-6);
    EXPECT_LT(r.depth_end, 1e-6);
  }
}

TEST(PenetrationRecovery, LinkInsideACylinderLeavesSlowly) {
  for (const double depth : {0.005, 0.02}) {
    Model model = straight();
    Obstacle o;
    o.radius = 0.2;
    o.center = Eigen::Vector2d(0.0, o.radius + model.link.L_SC - depth);  // beside link 6 (x = 0)
    model.obstacles.push_back(o);
    StepOptions opt;
    const Recovery r = run(model, opt, initial_state(model, StartParams{}), 1.0);
    const double bound =
        0.5 * model.n * model.link.m * opt.max_correction_speed * opt.max_correction_speed;
    std::printf(
        "%.0f mm inside a cylinder: kinetic energy max %.4f J (bound %.4f J), end %.2e J, "
        "depth left %.1e m\n",
        1e3 * depth, r.ke_max, bound, r.ke_end, r.depth_end);
    EXPECT_EQ(r.unconverged, 0);
    EXPECT_LE(r.ke_max, 1.01 * bound);
    EXPECT_LT(r.depth_end, 1e-6);
  }
}

// The snake is passive (no PD torques): the PD law (61)-(62) is explicit in the step
// (tau_C at q_M, u_A), and at dt = 1e-2 its derivative gain is far beyond the explicit limit
// (K_hd dt / Theta_1 = 4.4 for one link, more for the chain's fastest mode), so with the paper's
// gains the joints themselves blow up within 20 steps, contact or none: that, not the impact,
// made this test fail (inf kinetic energy) until the cause was found. README: time step limits.
TEST(PenetrationRecovery, CoarseStepImpactAddsNoEnergy) {
  // dt = 1e-2 at 3 m/s: 3 cm a step. Broadside (+y) into a cylinder and into the corner of a
  // box turned by 45 deg in front of link 6; frictionless ground, so nothing but the impact
  // changes the kinetic energy.
  for (int shape = 0; shape < 2; ++shape) {
    Model model = straight();
    model.ground_friction.mu_T = 0.0;
    model.control = ControlParams{0.0, 0.0, 0.0, 0.0};
    Obstacle o;
    const double y0 = model.link.L_SC + 0.1;
    if (shape == 0) {
      o.radius = 0.1;
      o.center = Eigen::Vector2d(0.03, y0 + 0.1);
    } else {
      o.shape = Obstacle::Shape::Box;
      o.size = Vec3(0.2, 0.2, 0.5);
      o.yaw = M_PI / 4;
      o.center = Eigen::Vector2d(0.03, y0 + 0.1 * std::sqrt(2.0));
    }
    model.obstacles.push_back(o);
    StepOptions opt;
    opt.dt = 1e-2;
    StartParams st;
    st.velocity = Vec3(0.0, 3.0, 0.0);
    const State s0 = initial_state(model, st);
    const double ke0 = kinetic_energy(model, s0);
    const Recovery r = run(model, opt, s0, 1.0);
    std::printf("coarse impact into %s: kinetic energy before %.4f J, max %.4f J, end %.4f J\n",
                shape == 0 ? "a cylinder" : "a box corner", ke0, r.ke_max, r.ke_end);
    EXPECT_EQ(r.unconverged, 0);
    EXPECT_LE(r.ke_max, ke0 * (1.0 + 1e-9));
    EXPECT_LT(r.ke_end, ke0);
  }
}

}  // namespace
}  // namespace snake
