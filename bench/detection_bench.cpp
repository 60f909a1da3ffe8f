// Obstacle detection cost per call: 11 links, a field of 10 / 100 / 1000 cylinders (most far from
// the snake), BruteForceDetector vs FclDetector.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <type_traits>
#include <vector>

#include "engine/contact.hpp"
#include "engine/kinematics.hpp"
#include "engine/model.hpp"
#include "engine/state.hpp"
#include "geometry/brute_force_detector.hpp"
#include "geometry/fcl_detector.hpp"
#include "tests/support/scenes.hpp"

namespace {

// Cylinders placed uniformly in a square of side 2 sqrt(N) m centred on the snake (about one
// obstacle per 4 m^2): most of them are far. A lateral-undulation-like bend of the snake.
struct Scene {
  snake::Model model;
  std::vector<snake::LinkPose> poses;
};

Scene make_scene(int N) {
  Scene s;
  s.model.obstacles = snake::scenes::random_cylinder_field(N);
  const snake::State st = snake::initial_state(s.model, snake::StartParams{});
  s.poses.resize(s.model.n);
  snake::link_poses(s.model, st.q, s.poses.data());
  return s;
}

template <class Detector>
void BM_Detect(benchmark::State& state) {
  const Scene s = make_scene(static_cast<int>(state.range(0)));
  Detector det(snake::contact_world(s.model));
  std::vector<snake::ContactPoint> out;
  out.reserve(256);
  for (auto _ : state) {
    out.clear();
    det.detect(s.poses.data(), 0.01, out);
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["contacts"] = static_cast<double>(out.size());
  if constexpr (std::is_same_v<Detector, snake::geometry::FclDetector>)
    state.counters["candidates"] = det.last_candidate_count();
}

}  // namespace

BENCHMARK_TEMPLATE(BM_Detect, snake::geometry::BruteForceDetector)->Arg(10)->Arg(100)->Arg(1000);
BENCHMARK_TEMPLATE(BM_Detect, snake::geometry::FclDetector)->Arg(10)->Arg(100)->Arg(1000);

// The one main() of snakesim_bench (CMake links benchmark::benchmark, not benchmark_main).
BENCHMARK_MAIN();
