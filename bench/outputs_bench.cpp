// What the outputs cost: 2 s of the paper scene run through the driver's run() (sim/driver.hpp)
// with the writers of `snakesim run`: `--outputs trajectory` (arg 0: trajectory.csv and the ledger
// totals that summary.json always has), the default outputs (arg 1), all of them with contacts.csv
// (arg 2). The step ledger and its totals are always on (the driver keeps them for the summary),
// so there is no run without them to compare with any more. The files go to a temporary folder
// (page cache, no fsync).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <memory>

#include "engine/contact.hpp"
#include "engine/kinematics.hpp"
#include "engine/ledger.hpp"
#include "geometry/fcl_detector.hpp"
#include "output/joint_writer.hpp"
#include "output/ledger_writers.hpp"
#include "output/run_writers.hpp"
#include "scene/scene.hpp"
#include "sim/driver.hpp"

#ifndef SNAKESIM_ASSETS
#define SNAKESIM_ASSETS "assets"
#endif

namespace {

using namespace snake;

void BM_PaperRunOutputs(benchmark::State& st) {
  io::SceneLoad l = io::load_scene(std::string(SNAKESIM_ASSETS) + "/scenes/paper.json");
  if (!l.ok) {
    st.SkipWithError("cannot load paper.json");
    return;
  }
  const io::Scene& s = l.scene;
  Options opt = s.options;
  opt.run.duration = 2.0;
  const std::string dir =
      (std::filesystem::temp_directory_path() / ("snakesim_bench_" + std::to_string(::getpid())))
          .string();
  std::filesystem::create_directories(dir);
  const int which = static_cast<int>(st.range(0));
  for (auto _ : st) {
    const double rate = opt.run.sample_rate;
    io::TrajectoryWriter traj(dir + "/trajectory.csv", rate);
    io::EventWriter events(dir + "/events.csv");
    io::JointWriter joints(dir + "/joints.csv", rate);
    io::EnergyWriter energy(dir + "/energy.csv", rate);
    io::ContactWriter contacts(dir + "/contacts.csv", rate);
    LedgerTotals totals;  // as run_to_dir's summary (the driver keeps its own too)
    std::vector<RunObserver*> obs{&traj, &totals};
    if (which == 1 || which == 2) obs.insert(obs.end(), {&events, &joints, &energy});
    if (which == 2) obs.push_back(&contacts);
    geometry::FclDetector det(contact_world(s.model));
    State state = initial_state(s.model, s.start);
    const RunResult r = run(s.model, opt, state, &det, obs);
    benchmark::DoNotOptimize(r.cg_end);
  }
  std::filesystem::remove_all(dir);
  st.SetLabel(which == 0   ? "--outputs trajectory"
              : which == 1 ? "default outputs"
                           : "--outputs all");
}
BENCHMARK(BM_PaperRunOutputs)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
