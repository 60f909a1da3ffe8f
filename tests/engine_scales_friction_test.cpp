// Friction of scales (issue 31): ground.friction_forward, friction_backward, friction_across.
// The friction set is the union of two half-ellipses, semi-axes mu_f lambda_N (resisting
// sliding toward the head), mu_b lambda_N (resisting sliding toward the tail) and mu_t lambda_N
// across, and the force is the one of maximum dissipation on it. Checked: the prox's identities;
// a straight snake sliding forward, backward and across stops after v^2 / (2 mu g) with each
// coefficient; slides at 30 and 150 deg to the axis follow the 2-D maximum-dissipation ODE of
// their half; lateral undulation with mu_b > mu_f moves forward, and Newton needs at most 1.5x
// the isotropic iterations on the paper scene.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <utility>

#include "engine/contact.hpp"
#include "engine/kinematics.hpp"
#include "engine/prox.hpp"
#include "engine/stepper.hpp"
#include "geometry/fcl_detector.hpp"
#include "scene/scene.hpp"
#include "sim/driver.hpp"
#include "tests/support/scenes.hpp"
#include "tests/support/slide_ode.hpp"

namespace snake {
namespace {

constexpr double kG = 9.81;
constexpr double kMuF = 0.1, kMuB = 0.3, kMuT = 0.5;

Model scales_snake(double mu_f = kMuF, double mu_b = kMuB, double mu_t = kMuT) {
  Model m;
  m.gait.type = GaitParams::Type::None;
  m.ground_friction.kind = FrictionLaw::Kind::Scales;
  m.ground_friction.mu_along = mu_f;
  m.ground_friction.mu_backward = mu_b;
  m.ground_friction.mu_across = mu_t;
  return m;
}

// In the union of half-ellipses (with a relative tolerance).
bool in_set(const Eigen::Vector2d& x, double rho, double s_f, double s_b, double s_t) {
  const double a = rho * (x(0) < 0.0 ? s_f : s_b), b = rho * s_t;
  return std::pow(x(0) / a, 2) + std::pow(x(1) / b, 2) <= 1.0 + 1e-12;
}

TEST(ScalesProx, IdentitiesOfTheHalfEllipses) {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> U(-3.0, 3.0), S(0.1, 1.0);
  double worst_idem = 0.0, worst_inside = 0.0, worst_ratio = 0.0, worst_ellipse = 0.0;
  for (int k = 0; k < 20000; ++k) {
    const double rho = std::abs(U(rng)) + 0.1, s_f = S(rng), s_b = S(rng), s_t = S(rng);
    const Eigen::Vector2d x(U(rng), U(rng)), y(U(rng), U(rng));
    const Eigen::Vector2d p = prox_scales(x, rho, s_f, s_b, s_t);
    ASSERT_TRUE(in_set(p, rho, s_f, s_b, s_t)) << "the prox lies in the set";
    EXPECT_EQ(p(0) < 0.0, x(0) < 0.0) << "and in x's half";
    // Idempotent.
    worst_idem = std::max(worst_idem, (prox_scales(p, rho, s_f, s_b, s_t) - p).norm());
    // A point of the set is its own prox.
    const Eigen::Vector2d in = 0.999 * p;
    worst_inside = std::max(worst_inside, (prox_scales(in, rho, s_f, s_b, s_t) - in).norm());
    // Non-expansive where it holds: two points of one half, in that half's norm |S^-1 .|.
    if ((x(0) < 0.0) == (y(0) < 0.0)) {
      const Eigen::Vector2d si(1.0 / (x(0) < 0.0 ? s_f : s_b), 1.0 / s_t);
      const Eigen::Vector2d q = prox_scales(y, rho, s_f, s_b, s_t);
      const double num = (p - q).cwiseProduct(si).norm(), den = (x - y).cwiseProduct(si).norm();
      if (den > 1e-12) worst_ratio = std::max(worst_ratio, num / den);
    }
    // s_f = s_b: the ellipse, S prox_disk(S^-1 x).
    const Eigen::Vector2d e = prox_scales(x, rho, s_f, s_f, s_t);
    const Eigen::Vector2d d = prox_disk(Eigen::Vector2d(x(0) / s_f, x(1) / s_t), rho);
    worst_ellipse = std::max(worst_ellipse, (e - Eigen::Vector2d(s_f * d(0), s_t * d(1))).norm());
  }
  std::printf(
      "prox_scales: idempotent %.1e, inside %.1e, Lipschitz (one half) %.6f, ellipse %.1e\n",
      worst_idem, worst_inside, worst_ratio, worst_ellipse);
  EXPECT_LT(worst_idem, 1e-12);
  EXPECT_LT(worst_inside, 1e-12);
  EXPECT_LE(worst_ratio, 1.0 + 1e-12);
  EXPECT_EQ(worst_ellipse, 0.0);
  // rho <= 0: the set {0}.
  EXPECT_EQ(prox_scales(Eigen::Vector2d(1.0, -2.0), 0.0, 0.5, 0.7, 0.9).norm(), 0.0);
}

struct Slide {
  Vec3 d;            // CG displacement [m]
  double v_end = 0;  // largest speed at the end [m/s]
  int unconverged = 0;
  double mean_iterations = 0.0;
};

Slide slide(const Model& model, const Vec3& v0, double T) {
  StepOptions opt;
  StartParams st;
  st.velocity = v0;
  State s = initial_state(model, st);
  const Vec3 c0 = center_of_gravity(model, s.q);
  Workspace ws(model);
  StepReport rep;
  Slide r;
  const long n = std::lround(T / opt.dt);
  for (long k = 0; k < n; ++k) {
    step(model, opt, opt.dt, nullptr, s, ws, rep);
    r.unconverged += rep.converged ? 0 : 1;
    r.mean_iterations += rep.iterations / static_cast<double>(n);
  }
  r.d = center_of_gravity(model, s.q) - c0;
  r.v_end = s.u.cwiseAbs().maxCoeff();
  return r;
}

// Straight along e_x, head at +x: forward is +x.
TEST(ScalesFriction, StraightSlideStopsAfterEachCoefficientsDistance) {
  const Model model = scales_snake();
  struct Case {
    const char* name;
    Vec3 v0;
    double mu;
  };
  for (const Case& c :
       {Case{"forward", Vec3(1, 0, 0), kMuF}, Case{"backward", Vec3(-1, 0, 0), kMuB},
        Case{"across", Vec3(0, 1, 0), kMuT}}) {
    const double expected = 1.0 / (2.0 * c.mu * kG), t_stop = 1.0 / (c.mu * kG);
    const Slide r = slide(model, c.v0, t_stop + 0.3);
    const double dist = r.d.head<2>().norm();
    std::printf("%s slide at 1 m/s: %.6f m, v^2/(2 mu g) = %.6f m (%.3f %%)\n", c.name, dist,
                expected, 100.0 * (dist / expected - 1.0));
    EXPECT_NEAR(dist / expected, 1.0, 0.005) << c.name;
    EXPECT_GT(r.d.head<2>().dot(c.v0.head<2>()), 0.999 * dist) << c.name << ": straight on";
    EXPECT_LT(r.v_end, 1e-9) << c.name << ": at rest";
    EXPECT_EQ(r.unconverged, 0) << c.name;
  }
}

// The same law on a terrain piece (the friction-law seam, engine/friction_law.hpp): a flat mesh
// under `ground: null`, the piece's friction the law's largest coefficient.
TEST(ScalesFriction, TerrainSlideStopsAfterEachCoefficientsDistance) {
  Model model = scales_snake();
  model.has_ground = false;
  TerrainPiece p;
  p.type = TerrainPiece::Type::Mesh;
  p.friction = model.ground_friction.max_mu();
  for (const Vec3& c : {Vec3(-3, -3, 0), Vec3(3, -3, 0), Vec3(3, 3, 0), Vec3(-3, 3, 0)})
    p.vertices.push_back(c);
  p.triangles = {{0, 1, 2}, {0, 2, 3}};
  model.terrain.push_back(p);
  geometry::FclDetector det(contact_world(model));
  for (const double sign : {1.0, -1.0}) {
    const double mu = sign > 0 ? kMuF : kMuB;
    StepOptions opt;
    StartParams st;
    st.velocity = Vec3(sign, 0, 0);
    State s = initial_state(model, st);
    const Vec3 c0 = center_of_gravity(model, s.q);
    Workspace ws(model);
    StepReport rep;
    int unconverged = 0;
    const long n = std::lround((1.0 / (mu * kG) + 0.3) / opt.dt);
    for (long k = 0; k < n; ++k) {
      step(model, opt, opt.dt, &det, s, ws, rep);
      unconverged += rep.converged ? 0 : 1;
    }
    const double dist = (center_of_gravity(model, s.q) - c0).head<2>().norm();
    const double expected = 1.0 / (2.0 * mu * kG);
    std::printf("terrain %s slide: %.6f m, v^2/(2 mu g) = %.6f m\n",
                sign > 0 ? "forward" : "backward", dist, expected);
    EXPECT_NEAR(dist / expected, 1.0, 0.005);
    EXPECT_EQ(unconverged, 0);
  }
}

using test::ode_slide;  // tests/support/slide_ode.hpp

class ScalesSlide : public ::testing::TestWithParam<double> {};

TEST_P(ScalesSlide, FollowsTheMaximumDissipationOdeOfItsHalf) {
  const double deg = GetParam(), th = deg * M_PI / 180.0;
  const Model model = scales_snake();
  const Vec3 v0(std::cos(th), std::sin(th), 0.0);
  const double mu_a = v0.x() > 0.0 ? kMuF : kMuB;  // toward the head: the forward half
  double t_stop = 0.0;
  const Eigen::Vector2d x_ode = ode_slide(mu_a, kMuT, v0.head<2>(), &t_stop);
  const Slide r = slide(model, v0, t_stop + 0.3);
  const double err = (r.d.head<2>() - x_ode).norm();
  std::printf(
      "scales slide at %g deg: (%.6f, %.6f) m, ODE (%.6f, %.6f) m, error %.2e m, %.2f "
      "iterations\n",
      deg, r.d.x(), r.d.y(), x_ode.x(), x_ode.y(), err, r.mean_iterations);
  EXPECT_EQ(r.unconverged, 0);
  EXPECT_LT(err, 1e-3 * x_ode.norm()) << deg << " deg";
  EXPECT_LT(r.v_end, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Angles, ScalesSlide, ::testing::Values(30.0, 150.0));

// The paper's gait on open ground with backward friction above forward: it moves forward (+x,
// the head's direction), and farther than with the two swapped (forward above backward).
TEST(ScalesFriction, LateralUndulationWithBackwardAboveForwardMovesForward) {
  io::SceneLoad l = io::load_scene(std::string(SNAKESIM_ASSETS) + "/scenes/scales.json");
  ASSERT_TRUE(l.ok);
  ASSERT_TRUE(l.scene.model.ground_friction.scales());
  ASSERT_GT(l.scene.model.ground_friction.mu_backward, l.scene.model.ground_friction.mu_along);
  Model sym = l.scene.model;  // swapped
  std::swap(sym.ground_friction.mu_along, sym.ground_friction.mu_backward);
  Options opt = l.scene.options;
  opt.run.duration = 10.0;
  double dx[2];
  for (int k = 0; k < 2; ++k) {
    const Model& model = k == 0 ? l.scene.model : sym;
    State s = initial_state(model, l.scene.start);
    const Vec3 c0 = center_of_gravity(model, s.q);
    const RunResult r = run(model, opt, s, nullptr, {});
    EXPECT_EQ(r.reason, StopReason::Completed);
    EXPECT_EQ(r.unconverged_steps, 0);
    dx[k] = center_of_gravity(model, s.q).x() - c0.x();
  }
  std::printf("scales.json 10 s: CG x %+.4f m; forward and backward swapped: %+.4f m\n", dx[0],
              dx[1]);
  EXPECT_GT(dx[0], 0.2);
  EXPECT_GT(dx[0], dx[1] + 0.05);
}

// Newton on the half-ellipses converges as well as on the ellipse: the paper scene (3 s) with
// scales needs at most 1.5x the isotropic iterations a step.
TEST(ScalesFriction, NewtonIterationsWithinOneAndAHalfOfIsotropic) {
  double it[3];
  for (int k = 0; k < 3; ++k) {
    io::Scene sc = scenes::paper_scene();
    sc.options.run.duration = 3.0;
    if (k == 1) {  // the ellipse
      sc.model.ground_friction.kind = FrictionLaw::Kind::Anisotropic;
      sc.model.ground_friction.mu_along = 0.05;
      sc.model.ground_friction.mu_across = 0.2;
    } else if (k == 2) {  // scales
      sc.model.ground_friction.kind = FrictionLaw::Kind::Scales;
      sc.model.ground_friction.mu_along = 0.05;
      sc.model.ground_friction.mu_backward = 0.15;
      sc.model.ground_friction.mu_across = 0.2;
    }
    geometry::FclDetector det(contact_world(sc.model));
    State s = initial_state(sc.model, sc.start);
    const RunResult r = run(sc.model, sc.options, s, &det, {});
    EXPECT_EQ(r.reason, StopReason::Completed);
    EXPECT_EQ(r.unconverged_steps, 0) << k;
    it[k] = r.mean_iterations;
  }
  std::printf(
      "paper scene 3 s, Newton iterations a step: isotropic %.3f, ellipse %.3f, scales %.3f\n",
      it[0], it[1], it[2]);
  EXPECT_LE(it[2], 1.5 * it[0]);
}

// The scene keys: the three coefficients make the scales law (and scene.json's writer repeats
// them); a missing or conflicting key is an error naming it; control.damping and
// implicit_damping load, a bad damping is an error.
TEST(ScalesScene, KeysLoadAndBadCombinationsNameTheField) {
  auto parse = [](const std::string& t) { return io::parse_scene(t, "scene.json", "."); };
  const io::SceneLoad r = parse(
      R"({"ground": {"friction_forward": 0.05, "friction_backward": 0.2, "friction_across": 0.3},
          "control": {"damping": "joint", "implicit_damping": true}})");
  ASSERT_TRUE(r.ok) << (r.errors.empty() ? "" : r.errors[0]);
  const FrictionLaw& law = r.scene.model.ground_friction;
  EXPECT_TRUE(law.scales());
  EXPECT_DOUBLE_EQ(law.mu_along, 0.05);
  EXPECT_DOUBLE_EQ(law.mu_backward, 0.2);
  EXPECT_DOUBLE_EQ(law.mu_across, 0.3);
  EXPECT_DOUBLE_EQ(law.max_mu(), 0.3);
  EXPECT_EQ(r.scene.model.control.damping, ControlParams::Damping::Joint);
  EXPECT_TRUE(r.scene.model.control.implicit_damping);
  const io::SceneLoad d = parse("{}");
  ASSERT_TRUE(d.ok);
  EXPECT_EQ(d.scene.model.control.damping, ControlParams::Damping::Body);  // the paper's
  EXPECT_FALSE(d.scene.model.control.implicit_damping);
  struct Case {
    const char* text;
    const char* line;
  };
  const Case cases[] = {
      {R"({"ground": {"friction_forward": 0.05, "friction_across": 0.3}})",
       "scene.json: ground.friction_backward: must be given with ground.friction_forward"},
      {R"({"ground": {"friction_forward": 0.05, "friction_backward": 0.2}})",
       "scene.json: ground.friction_across: must be given with ground.friction_forward and "
       "friction_backward"},
      {R"({"ground": {"friction_forward": 0.05, "friction_backward": 0.2, "friction_across": 0.3,
                      "friction_along": 0.1}})",
       "scene.json: ground.friction_along: not together with ground.friction_forward and "
       "friction_backward"},
      {R"({"ground": {"friction_forward": 0.05, "friction_backward": 0.2, "friction_across": 0.3,
                      "friction": 0.1}})",
       "scene.json: ground.friction: not together with ground.friction_forward and "
       "friction_backward"},
      {R"({"ground": {"friction_forward": 0, "friction_backward": 0.2, "friction_across": 0.3}})",
       "scene.json: ground.friction_forward: must be > 0"},
      {R"({"control": {"damping": "wheel"}})",
       "scene.json: control.damping: unknown damping \"wheel\" (expected body, joint)"},
  };
  for (const Case& c : cases) {
    const io::SceneLoad e = parse(c.text);
    EXPECT_FALSE(e.ok) << c.text;
    bool found = false;
    for (const std::string& line : e.errors) found = found || line.rfind(c.line, 0) == 0;
    EXPECT_TRUE(found) << c.text << "\n  wanted: " << c.line
                       << "\n  got: " << (e.errors.empty() ? "(none)" : e.errors[0]);
  }
}

}  // namespace
}  // namespace snake
