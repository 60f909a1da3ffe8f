// Cost of one Moreau step: the paper scene at dt = 1e-3, scaling in links and obstacles, and
// the share of a step spent in detection, assembly and solve. Each benchmark first runs the
// scene for a while (so the snake is undulating among contacts), then times steps from there;
// the residual reached is reported beside the time.
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <random>

#include "engine/contact.hpp"
#include "engine/kinematics.hpp"
#include "engine/stepper.hpp"
#include "geometry/fcl_detector.hpp"
#include "scene/scene.hpp"
#include "tests/support/scenes.hpp"

#ifndef SNAKESIM_ASSETS
#define SNAKESIM_ASSETS "assets"
#endif

namespace {

using namespace snake;

io::Scene load(const std::string& name) { return scenes::asset_scene(name); }
using scenes::paper_scene;

// Obstacles on a jittered grid around the path, `count` of them, radius 0.05-0.25 m, none on
// the start.
std::vector<Obstacle> field(int count) {
  std::vector<Obstacle> v;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(0.0, 1.0);
  const int side = static_cast<int>(std::ceil(std::sqrt(count)));
  const double pitch = 1.0;
  while (static_cast<int>(v.size()) < count) {
    const int k = static_cast<int>(v.size());
    Obstacle o;
    o.center = Eigen::Vector2d((k % side - side / 2) * pitch + 0.3 * U(rng),
                               (k / side - side / 2) * pitch + 0.3 * U(rng));
    o.radius = 0.05 + 0.2 * U(rng);
    if (std::abs(o.center.y()) < 0.6 && std::abs(o.center.x()) < 2.2) o.center.y() += 1.6;
    v.push_back(o);
  }
  return v;
}

void run_steps(benchmark::State& st, Model model, StepOptions opt, double warmup,
               bool stage_shares = false, StartParams start = StartParams{}) {
  std::unique_ptr<ObstacleDetector> det;
  if (!model.obstacles.empty() || !model.terrain.empty())
    det = std::make_unique<geometry::FclDetector>(contact_world(model));
  State s = initial_state(model, start);
  Workspace ws(model);
  StepReport rep;
  for (long k = 0; k < std::lround(warmup / opt.dt); ++k)
    step(model, opt, opt.dt, det.get(), s, ws, rep);
  double worst = 0.0, iters = 0.0, chords = 0.0, contacts = 0.0;
  long n = 0, fallbacks = 0, unconverged = 0;
  StageTimes times;
  StepHooks hooks;
  if (stage_shares) hooks.stage_times = &times;
  for (auto _ : st) {
    step(model, opt, opt.dt, det.get(), s, ws, rep, hooks);
    worst = std::max(worst, rep.residual);
    iters += rep.iterations;
    chords += rep.chord_steps;
    contacts += rep.active_ground + rep.active_obstacle;
    fallbacks += rep.used_fallback;
    unconverged += !rep.converged;
    ++n;
  }
  st.counters["residual"] = worst;
  st.counters["iterations"] = iters / std::max<long>(n, 1);
  st.counters["chords"] = chords / std::max<long>(n, 1);
  st.counters["contacts"] = contacts / std::max<long>(n, 1);
  st.counters["fallbacks"] = static_cast<double>(fallbacks);  // steps finished by Gauss-Seidel
  st.counters["unconverged"] = static_cast<double>(unconverged);
  if (stage_shares) {
    // Share of the step per stage [%], from the stepper's own stage clock.
    double total = 0.0;
    for (double t : times.seconds) total += t;
    const char* names[] = {"smooth%", "joints%",   "detect%", "assembly%",
                           "solve%",  "endpoint%", "diag%"};
    for (int k = 0; k < static_cast<int>(Stage::Count); ++k)
      st.counters[names[k]] = 100.0 * times.seconds[k] / std::max(total, 1e-300);
  }
}

void BM_PaperStep(benchmark::State& st) {
  const io::Scene sc = paper_scene();
  run_steps(st, sc.model, sc.options.step, 2.0);
}
// A fixed 20 s of simulated time (t = 2 s to 22 s), so every run times the same steps.
BENCHMARK(BM_PaperStep)->Unit(benchmark::kMicrosecond)->Iterations(20000)->Repetitions(3);

// The paper's own activation, g(q_M) <= tol with the law on gamma_N (predictive_contacts off).
void BM_PaperStepPaperActivation(benchmark::State& st) {
  io::Scene sc = paper_scene();
  sc.options.step.predictive_contacts = false;
  run_steps(st, sc.model, sc.options.step, 2.0);
}
BENCHMARK(BM_PaperStepPaperActivation)
    ->Unit(benchmark::kMicrosecond)
    ->Iterations(20000)
    ->Repetitions(3);

void BM_OpenGroundStepLinks(benchmark::State& st) {
  io::Scene sc = paper_scene();
  sc.model.obstacles.clear();
  sc.model.n = static_cast<int>(st.range(0));
  run_steps(st, sc.model, sc.options.step, 1.0);
}
BENCHMARK(BM_OpenGroundStepLinks)
    ->Arg(5)
    ->Arg(11)
    ->Arg(22)
    ->Arg(44)
    ->Arg(88)
    ->Unit(benchmark::kMicrosecond);

void BM_StepObstacles(benchmark::State& st) {
  io::Scene sc = paper_scene();
  sc.model.obstacles = field(static_cast<int>(st.range(0)));
  run_steps(st, sc.model, sc.options.step, 1.0);
}
BENCHMARK(BM_StepObstacles)->Arg(0)->Arg(10)->Arg(100)->Arg(1000)->Unit(benchmark::kMicrosecond);

// Far obstacles at field scale: N random cylinders (radius 0.05-0.25 m, about one per 4 m^2) in a
// square around the snake, none within 3 m of its path. Registered once; a step must cost
// O(links log N) in them, so 1e3, 1e4 and 1e5 obstacles should take nearly the same time.
std::vector<Obstacle> far_field(int count) {
  std::vector<Obstacle> v;
  v.reserve(count);
  std::mt19937_64 rng(11);
  const double half = std::sqrt(4.0 * count) / 2.0 + 4.0;
  std::uniform_real_distribution<double> U(-half, half), R(0.05, 0.25);
  while (static_cast<int>(v.size()) < count) {
    Obstacle o;
    o.center = Eigen::Vector2d(U(rng), U(rng));
    o.radius = R(rng);
    if (std::abs(o.center.y()) < 3.0 && std::abs(o.center.x()) < 5.0) continue;
    v.push_back(o);
  }
  return v;
}

void BM_StepFarObstacles(benchmark::State& st) {
  io::Scene sc = paper_scene();
  sc.model.obstacles = far_field(static_cast<int>(st.range(0)));
  run_steps(st, sc.model, sc.options.step, 0.2);
}
BENCHMARK(BM_StepFarObstacles)->Arg(1000)->Arg(10000)->Arg(100000)->Unit(benchmark::kMicrosecond);

// The rubble scene (assets/scenes/rubble.json: 5 cm stones on a heightfield of 45k
// triangles), after 2 s, with the stage shares (detect% is the terrain detection's share).
void BM_RubbleStep(benchmark::State& st) {
  const io::Scene sc = load("rubble.json");
  run_steps(st, sc.model, sc.options.step, 2.0, true, sc.start);
}
BENCHMARK(BM_RubbleStep)->Unit(benchmark::kMicrosecond)->Iterations(5000);

// The rolling gait (assets/scenes/rolling.json: contact-point friction on redundant resting
// contacts) after 2 s, with the stage shares; `fallbacks` and `unconverged` count its hard steps.
void BM_RollingStep(benchmark::State& st) {
  const io::Scene sc = load("rolling.json");
  run_steps(st, sc.model, sc.options.step, 2.0, true, sc.start);
}
BENCHMARK(BM_RollingStep)->Unit(benchmark::kMicrosecond)->Iterations(5000);

// Share of a paper-scene step by stage, timed inside the step (the clock adds ~5 % to the step).
void BM_PaperStepStages(benchmark::State& st) {
  const io::Scene sc = paper_scene();
  run_steps(st, sc.model, sc.options.step, 2.0, true);
}
BENCHMARK(BM_PaperStepStages)->Unit(benchmark::kMicrosecond)->Iterations(20000);

// Detection alone (both calls of a step), and a step without obstacle detection.
void BM_PaperDetectionOnly(benchmark::State& st) {
  const io::Scene sc = paper_scene();
  geometry::FclDetector det(contact_world(sc.model));
  State s = initial_state(sc.model, StartParams{});
  std::vector<LinkPose> P(sc.model.n);
  link_poses(sc.model, s.q, P.data());
  std::vector<ContactPoint> out;
  out.reserve(256);
  for (auto _ : st) {
    out.clear();
    det.detect(P.data(), 0.05, out);
    det.detect(P.data(), 0.0, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_PaperDetectionOnly)->Unit(benchmark::kMicrosecond);

void BM_PaperStepNoObstacleDetection(benchmark::State& st) {
  io::Scene sc = paper_scene();
  sc.model.obstacles.clear();
  run_steps(st, sc.model, sc.options.step, 2.0);
}
BENCHMARK(BM_PaperStepNoObstacleDetection)->Unit(benchmark::kMicrosecond);

}  // namespace
