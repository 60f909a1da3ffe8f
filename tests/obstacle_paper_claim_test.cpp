// The paper's claim (section VII, Fig. 7): with lateral undulation the snake robot moves forward
// along e_x by pushing against the obstacles, where on open ground with the same low isotropic
// friction (mu_T = 0.05) it makes no headway. Run on assets/scenes/paper.json and
// assets/scenes/open_ground.json for 30 s, over perturbed starts (obstacle runs are chaotic).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "engine/contact.hpp"
#include "engine/kinematics.hpp"
#include "engine/stepper.hpp"
#include "geometry/fcl_detector.hpp"
#include "scene/scene.hpp"
#include "sim/driver.hpp"
#include "tests/support/scenes.hpp"

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
#define SNAKESIM_TEST_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || \
    __has_feature(memory_sanitizer) || __has_feature(undefined_behavior_sanitizer)
#define SNAKESIM_TEST_SANITIZED 1
#endif
#endif
#ifndef SNAKESIM_TEST_SANITIZED
#define SNAKESIM_TEST_SANITIZED 0
#endif

namespace snake {
namespace {

constexpr double kPi = 3.14159265358979323846;

io::Scene load(const std::string& name) { return scenes::asset_scene(name); }

struct Progress {
  double dx = 0.0;  // x_CG(end) - x_CG(start) [m]
  RunResult result;
};

Progress run_scene(const io::Scene& scene, double duration, double dy, double dheading_deg) {
  Options opt = scene.options;
  opt.run.duration = duration;
  StartParams start = scene.start;
  start.position.y() += dy;
  start.heading += dheading_deg * kPi / 180.0;
  State state = initial_state(scene.model, start);
  geometry::FclDetector detector(contact_world(scene.model));
  Progress p;
  p.result = run(scene.model, opt, state, scene.model.obstacles.empty() ? nullptr : &detector, {});
  p.dx = p.result.cg_end.x() - p.result.cg_start.x();
  return p;
}

TEST(ObstaclePaperClaim, ObstaclesCarryTheSnakeAlongXOpenGroundDoesNot) {
  const io::Scene paper = load("paper.json");
  const io::Scene open = load("open_ground.json");
  ASSERT_EQ(paper.model.obstacles.size(), 10u);
  ASSERT_TRUE(open.model.obstacles.empty());
  // Under a sanitizer (5-10x slower) the claim is checked over a shorter run and fewer starts.
  const double T = SNAKESIM_TEST_SANITIZED ? 12.0 : 30.0;
  const int n_starts = SNAKESIM_TEST_SANITIZED ? 1 : 3;
  // The margin over open ground: at 30 s the obstacles give +6.08 m against -0.40 m on open
  // ground (6.5 m more, the same to 1 cm over perturbed starts of up to 1 mm / 0.1 deg); at 12 s
  // +2.93 m against -0.15 m. The margins leave room for half of that to be lost.
  const double margin = SNAKESIM_TEST_SANITIZED ? 1.5 : 3.0;

  const Progress o = run_scene(open, T, 0.0, 0.0);
  ASSERT_EQ(o.result.reason, StopReason::Completed) << o.result.message;
  std::printf("open ground, %.0f s: dx_CG %+.3f m\n", T, o.dx);

  // Perturbed starts: the scene's start, 1 um sideways, 1e-4 deg of heading.
  const double dy[3] = {0.0, 1e-6, 0.0}, dh[3] = {0.0, 0.0, 1e-4};
  for (int k = 0; k < n_starts; ++k) {
    const Progress p = run_scene(paper, T, dy[k], dh[k]);
    std::printf(
        "paper.json, %.0f s, start dy %.0e m, dheading %.0e deg: dx_CG %+.3f m "
        "(open ground %+.3f m), y_CG end %+.3f m, max penetration %.2e m, "
        "unconverged steps %ld\n",
        T, dy[k], dh[k], p.dx, o.dx, p.result.cg_end.y(), p.result.max_penetration,
        p.result.unconverged_steps);
    ASSERT_EQ(p.result.reason, StopReason::Completed) << p.result.message;
    EXPECT_EQ(p.result.unconverged_steps, 0);
    EXPECT_LT(p.result.max_penetration, 1e-2);
    EXPECT_GE(p.dx, o.dx + margin) << "start " << k;
  }
}

// Chord steps (engine/solver.hpp) change the work of the contact solve, not its answer: over
// the first 3 s of the paper scene (the snake reaches the first obstacle), with and without
// them, every step meets the tolerance, the CG paths agree to far below a millimetre, and the
// chord steps replace full Newton steps (each of which factors the Newton matrix anew).
TEST(ObstaclePaperClaim, ChordStepsChangeTheWorkNotTheAnswer) {
  const io::Scene paper = load("paper.json");
  struct Totals {
    long full = 0, chords = 0;
    double worst = 0.0;
    Eigen::Vector3d cg;
  };
  auto simulate = [&](bool chords) {
    StepOptions opt = paper.options.step;
    opt.chord_steps = chords;
    State s = initial_state(paper.model, paper.start);
    geometry::FclDetector det(contact_world(paper.model));
    Workspace ws(paper.model);
    StepReport rep;
    Totals t;
    for (int k = 0; k < 3000; ++k) {
      step(paper.model, opt, opt.dt, &det, s, ws, rep);
      EXPECT_TRUE(rep.converged) << "step " << k;
      t.full += rep.iterations - rep.chord_steps;
      t.chords += rep.chord_steps;
      t.worst = std::max(t.worst, rep.residual);
    }
    t.cg = center_of_gravity(paper.model, s.q);
    return t;
  };
  const Totals with = simulate(true), without = simulate(false);
  EXPECT_EQ(without.chords, 0);
  EXPECT_GT(with.chords, 300) << "chord steps in 3000 steps";
  EXPECT_LT(with.full, without.full - with.chords / 2) << "full Newton steps saved";
  EXPECT_LE(with.worst, paper.options.step.tolerance);
  EXPECT_LE(without.worst, paper.options.step.tolerance);
  EXPECT_LT((with.cg - without.cg).norm(), 1e-6)
      << with.cg.transpose() << " / " << without.cg.transpose();
  std::printf(
      "3 s of paper.json: %ld full Newton steps and %ld chord steps (without chords: %ld full), "
      "CG difference %.2e m\n",
      with.full, with.chords, without.full, (with.cg - without.cg).norm());
}

}  // namespace
}  // namespace snake
