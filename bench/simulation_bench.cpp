// The Simulation facade (sim/simulation.hpp) from C++: the reference for the Python module's
// per-call overhead (tools/bench_python.py times the same steps through `snakesim`).
#include <benchmark/benchmark.h>

#include <string>

#include "sim/simulation.hpp"

namespace {

snake::io::Scene paper() {
  return snake::load_scene_or_throw(std::string(SNAKESIM_ASSETS) + "/scenes/paper.json");
}

// One step() call a time, after 2 s of warm-up: the same fixed 20 s as BM_PaperStep.
void BM_SimulationStep(benchmark::State& st) {
  snake::Simulation sim(paper());
  sim.run(2.0);
  for (auto _ : st) benchmark::DoNotOptimize(sim.step(1));
}
BENCHMARK(BM_SimulationStep)->Unit(benchmark::kMicrosecond)->Iterations(20000)->Repetitions(3);

// run(20 s) in one call after the warm-up; reported per step.
void BM_SimulationRun(benchmark::State& st) {
  for (auto _ : st) {
    st.PauseTiming();
    snake::Simulation sim(paper());
    sim.run(2.0);
    st.ResumeTiming();
    benchmark::DoNotOptimize(sim.run(20.0));
  }
  st.counters["us_per_step"] =
      benchmark::Counter(20000.0 * static_cast<double>(st.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_SimulationRun)->Unit(benchmark::kMillisecond)->Iterations(1)->Repetitions(3);

}  // namespace
