// Every friction law converges (issue 12): the prox equations (60) solved to solver.tolerance
// on every step of the paper scene and of open ground over the gait's 20 s, with friction at
// the sphere centre (the paper), at the contact point, and anisotropic (along 0.05, across 0.5),
// and on the sidewinding scene. Before the resting band (StepOptions::contact_slop) the tiny gaps
// of resting contacts asked redundant contacts for normal velocities no rigid motion has:
// contact_point then left 797 of 20,000 steps on open ground unconverged and 17,676 on the
// fallback (555 iterations a step). Bounds: a small multiple of what the code achieves
// (measured numbers in each test's printout).
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>
#include <string>

#include "engine/kinematics.hpp"
#include "engine/stepper.hpp"
#include "geometry/fcl_detector.hpp"
#include "scene/scene.hpp"

namespace snake {
namespace {

struct Convergence {
  long steps = 0, unconverged = 0, fallback = 0;
  double mean_iterations = 0.0, worst_residual = 0.0;
};

enum class Friction { Isotropic, Anisotropic };

Convergence run_scene(const std::string& name, FrictionPoint fp, Friction fr, double duration) {
  io::SceneLoad l = io::load_scene(std::string(SNAKESIM_ASSETS) + "/scenes/" + name);
  EXPECT_TRUE(l.ok) << name;
  Model model = l.scene.model;
  StepOptions opt = l.scene.options.step;
  opt.friction_point = fp;
  if (fr == Friction::Anisotropic) {
    model.ground_friction.kind = FrictionLaw::Kind::Anisotropic;
    model.ground_friction.mu_along = 0.05;
    model.ground_friction.mu_across = 0.5;
  }
  std::unique_ptr<geometry::FclDetector> det;
  if (!model.obstacles.empty() || !model.terrain.empty())
    det = std::make_unique<geometry::FclDetector>(contact_world(model));
  State s = initial_state(model, l.scene.start);
  Workspace ws(model);
  StepReport rep;
  Convergence c;
  long iterations = 0;
  const long n = static_cast<long>(duration / opt.dt + 0.5);
  for (long k = 0; k < n; ++k) {
    step(model, opt, opt.dt, det.get(), s, ws, rep);
    ++c.steps;
    c.unconverged += rep.converged ? 0 : 1;
    c.fallback += rep.used_fallback ? 1 : 0;
    iterations += rep.iterations;
    c.worst_residual = std::max(c.worst_residual, rep.residual);
  }
  c.mean_iterations = static_cast<double>(iterations) / static_cast<double>(c.steps);
  std::printf(
      "%s, %s friction%s: %ld steps, %ld unconverged, %ld on the fallback, %.3f iterations "
      "a step, worst residual %.1e N s\n",
      name.c_str(), fp == FrictionPoint::ContactPoint ? "contact-point" : "sphere-centre",
      fr == Friction::Anisotropic ? " (along 0.05, across 0.5)" : "", c.steps, c.unconverged,
      c.fallback, c.mean_iterations, c.worst_residual);
  return c;
}

class EveryLawConverges : public ::testing::TestWithParam<const char*> {};

// contact_point: 0 unconverged steps, and at most twice the iterations of the paper's law
// (issue 12's floor); measured 1.03 times on both scenes, 0 fallback steps.
TEST_P(EveryLawConverges, ContactPointFriction) {
  const Convergence sc =
      run_scene(GetParam(), FrictionPoint::SphereCentre, Friction::Isotropic, 20.0);
  const Convergence cp =
      run_scene(GetParam(), FrictionPoint::ContactPoint, Friction::Isotropic, 20.0);
  EXPECT_EQ(sc.unconverged, 0);
  EXPECT_EQ(cp.unconverged, 0);
  EXPECT_LE(cp.fallback, 2);
  EXPECT_LE(cp.mean_iterations, 1.2 * sc.mean_iterations);
}

// Anisotropic friction (the ellipse): 0 unconverged steps, at most 1.5 times the iterations of
// the isotropic law at the sphere centre (issue 12's floor); measured 1.31 times on the paper
// scene (more contacts stick across the links), 0.71 on open ground; at the contact point 1.55
// and 1.01. (With r_T unscaled on the ellipse: 1.50 and 1.03.)
TEST_P(EveryLawConverges, AnisotropicFriction) {
  const Convergence iso =
      run_scene(GetParam(), FrictionPoint::SphereCentre, Friction::Isotropic, 20.0);
  const Convergence an =
      run_scene(GetParam(), FrictionPoint::SphereCentre, Friction::Anisotropic, 20.0);
  const Convergence an_cp =
      run_scene(GetParam(), FrictionPoint::ContactPoint, Friction::Anisotropic, 20.0);
  EXPECT_EQ(an.unconverged, 0);
  EXPECT_EQ(an_cp.unconverged, 0);
  EXPECT_LE(an.mean_iterations, 1.4 * iso.mean_iterations);
  EXPECT_LE(an_cp.mean_iterations, 1.7 * iso.mean_iterations);
}

INSTANTIATE_TEST_SUITE_P(Scenes, EveryLawConverges,
                         ::testing::Values("paper.json", "open_ground.json"),
                         [](const ::testing::TestParamInfo<const char*>& i) {
                           return std::string(i.param).substr(0, std::string(i.param).find('.')) ==
                                          "paper"
                                      ? std::string("Paper")
                                      : std::string("OpenGround");
                         });

// The sidewinding scene (a 3-D gait lifting parts of the body): every step of its 20 s converges.
TEST(EveryStepConverges, Sidewinding) {
  const Convergence c =
      run_scene("sidewinding.json", FrictionPoint::SphereCentre, Friction::Isotropic, 20.0);
  EXPECT_EQ(c.unconverged, 0);
  EXPECT_LE(c.mean_iterations, 3.5);  // measured 2.84
}

}  // namespace
}  // namespace snake
