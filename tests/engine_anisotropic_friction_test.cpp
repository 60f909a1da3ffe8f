// Anisotropic ground friction (issue 12): the friction set of a ground contact is the ellipse
// with semi-axes mu_along lambda_N and mu_across lambda_N along and across the link's axis, and
// the force is the one of maximum dissipation, F = -lambda_N (mu_a^2 v_a, mu_c^2 v_c) /
// sqrt(mu_a^2 v_a^2 + mu_c^2 v_c^2). Checked against the analytic cases: a straight snake
// sliding along, across and at 30 and 60 degrees to its axis follows the 2-D ODE of that law
// (integrated here), it sticks on a slope below each direction's limit atan(mu) and slides
// above it, and the paper's gait moves forward on such ground.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "engine/kinematics.hpp"
#include "engine/runner.hpp"
#include "engine/stepper.hpp"
#include "scene/scene.hpp"
#include "tests/support/slide_ode.hpp"

namespace snake {
namespace {

constexpr double kG = 9.81;

Model aniso_snake(double mu_along, double mu_across) {
  Model m;
  m.gait.type = GaitParams::Type::None;
  m.ground_friction.kind = FrictionLaw::Kind::Anisotropic;
  m.ground_friction.mu_along = mu_along;
  m.ground_friction.mu_across = mu_across;
  return m;
}

struct Sim {
  State s;
  int unconverged = 0;
  double max_iterations_mean = 0.0;
};

Sim simulate(const Model& model, const StepOptions& opt, State s, double t) {
  Workspace ws(model);
  StepReport rep;
  Sim r;
  const long n = std::lround(t / opt.dt);
  double it = 0.0;
  for (long k = 0; k < n; ++k) {
    step(model, opt, opt.dt, nullptr, s, ws, rep);
    r.unconverged += rep.converged ? 0 : 1;
    it += rep.iterations;
  }
  r.s = s;
  r.max_iterations_mean = n > 0 ? it / n : 0.0;
  return r;
}

using test::ode_slide;  // tests/support/slide_ode.hpp

class AnisotropicSlide : public ::testing::TestWithParam<double> {};

TEST_P(AnisotropicSlide, FollowsTheMaximumDissipationOde) {
  const double deg = GetParam(), th = deg * M_PI / 180.0;
  const double mu_a = 0.1, mu_c = 0.3, v0 = 1.0;
  const Model model = aniso_snake(mu_a, mu_c);  // heading 0: the axis is e_x
  StepOptions opt;
  StartParams st;
  st.velocity = Vec3(v0 * std::cos(th), v0 * std::sin(th), 0.0);
  const State s0 = initial_state(model, st);
  double t_stop = 0.0;
  const Eigen::Vector2d x_ode = ode_slide(mu_a, mu_c, st.velocity.head<2>(), &t_stop);
  const Sim r = simulate(model, opt, s0, t_stop + 0.3);
  const Vec3 d = center_of_gravity(model, r.s.q) - center_of_gravity(model, s0.q);
  const double err = (d.head<2>() - x_ode).norm();
  std::printf("slide at %g deg: (%.6f, %.6f) m, ODE (%.6f, %.6f) m, error %.2e m, stop %.3f s\n",
              deg, d.x(), d.y(), x_ode.x(), x_ode.y(), err, t_stop);
  EXPECT_EQ(r.unconverged, 0);
  EXPECT_LT(err, 1e-3) << "slide at " << deg << " deg";
  EXPECT_LT(r.s.u.cwiseAbs().maxCoeff(), 1e-9) << "at rest after the stop";
  // Not the isotropic law: with mu_a < mu_c an oblique slide turns towards the axis.
  if (deg > 0.0 && deg < 90.0) {
    EXPECT_LT(std::atan2(d.y(), d.x()), th - 0.05);
  }
}

INSTANTIATE_TEST_SUITE_P(Angles, AnisotropicSlide, ::testing::Values(0.0, 30.0, 60.0, 90.0));

Vec3 slope_gravity(double deg, bool across) {  // the plane falls towards -x (along) or -y
  const double a = deg * M_PI / 180.0;
  return across ? Vec3(0.0, -kG * std::sin(a), -kG * std::cos(a))
                : Vec3(-kG * std::sin(a), 0.0, -kG * std::cos(a));
}

TEST(AnisotropicFriction, SticksBelowEachDirectionsLimitAndSlidesAbove) {
  const double mu_a = 0.05, mu_c = 0.5;  // atan: 2.86 and 26.6 deg
  StepOptions opt;
  const double T = 1.0;
  auto moved = [&](double deg, bool across, Vec3* v_end = nullptr) {
    Model model = aniso_snake(mu_a, mu_c);
    model.gravity = slope_gravity(deg, across);
    const State s0 = initial_state(model, StartParams{});
    const Sim r = simulate(model, opt, s0, T);
    EXPECT_EQ(r.unconverged, 0);
    if (v_end) *v_end = r.s.u.head<3>();
    return (center_of_gravity(model, r.s.q) - center_of_gravity(model, s0.q)).norm();
  };
  // Along the axis: sticks at 2.5 deg, slides at 5 deg with a = g (sin - mu_a cos).
  EXPECT_LT(moved(2.5, false), 1e-9);
  Vec3 v;
  const double x5 = moved(5.0, false, &v);
  const double a5 = kG * (std::sin(5.0 * M_PI / 180) - mu_a * std::cos(5.0 * M_PI / 180));
  EXPECT_NEAR(x5, 0.5 * a5 * T * T, 1e-6 * 0.5 * a5 * T * T);
  EXPECT_NEAR(v.norm(), a5 * T, 1e-6 * a5 * T);
  // Across: the same 5 deg sticks (mu_c holds it), 25 deg sticks, 30 deg slides.
  EXPECT_LT(moved(5.0, true), 1e-9);
  EXPECT_LT(moved(25.0, true), 1e-9);
  const double x30 = moved(30.0, true, &v);
  const double a30 = kG * (std::sin(30.0 * M_PI / 180) - mu_c * std::cos(30.0 * M_PI / 180));
  EXPECT_NEAR(x30, 0.5 * a30 * T * T, 1e-6 * 0.5 * a30 * T * T);
}

TEST(AnisotropicFriction, EqualCoefficientsAreTheIsotropicLaw) {
  // along = across = mu: the ellipse is the disk, the trajectory that of mu_T = mu (the frame
  // differs, so not bit for bit).
  Model iso;
  iso.gait.type = GaitParams::Type::None;
  iso.ground_friction.mu_T = 0.2;
  const Model an = aniso_snake(0.2, 0.2);
  StepOptions opt;
  StartParams st;
  st.velocity = Vec3(0.6, 0.8, 0.0);
  const Sim a = simulate(iso, opt, initial_state(iso, st), 0.6);
  const Sim b = simulate(an, opt, initial_state(an, st), 0.6);
  EXPECT_LT((a.s.q - b.s.q).cwiseAbs().maxCoeff(), 1e-9);
}

TEST(AnisotropicFriction, PaperGaitMovesForwardOnOpenGround) {
  io::SceneLoad l =
      io::load_scene(std::string(SNAKESIM_ASSETS) + "/scenes/anisotropic_open_ground.json");
  ASSERT_TRUE(l.ok);
  ASSERT_TRUE(l.scene.model.ground_friction.anisotropic());
  const Model& model = l.scene.model;
  const State s0 = initial_state(model, l.scene.start);
  const Sim r = simulate(model, l.scene.options.step, s0, 5.0);
  const Vec3 d = center_of_gravity(model, r.s.q) - center_of_gravity(model, s0.q);
  std::printf(
      "paper gait, along 0.05, across 0.5: CG moved (%.4f, %.4f) m in %g s, %.2f iterations\n",
      d.x(), d.y(), 5.0, r.max_iterations_mean);
  EXPECT_EQ(r.unconverged, 0);
  EXPECT_GT(d.x(), 0.1) << "the head's direction is +x";
}

}  // namespace
}  // namespace snake
