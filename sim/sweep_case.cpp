#include "sim/sweep_case.hpp"

#include <sys/stat.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <new>

#include "sim/run_dir.hpp"
#include "sim/simulation.hpp"
#include "sweep/sweep_results.hpp"

namespace snake {

namespace {

using Clock = std::chrono::steady_clock;

// DIR/runs/case_..._rR of --keep-runs: made as a real folder. A symlink planted there (or at
// DIR/runs) is removed, never followed, as rename replaces a symlink at an output's name.
bool make_run_dir(const std::string& runs, const std::string& dir, std::string& error) {
  for (const std::string& d : {runs, dir}) {
    struct stat st {};
    if (::lstat(d.c_str(), &st) == 0 && S_ISLNK(st.st_mode) && ::unlink(d.c_str()) != 0) {
      error = d + ": cannot remove the symlink standing there: " + std::strerror(errno);
      return false;
    }
    if (::mkdir(d.c_str(), 0777) != 0 && errno != EEXIST) {
      error = d + ": cannot create directory: " + std::strerror(errno);
      return false;
    }
    if (::lstat(d.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
      error = d + ": exists and is not a directory";
      return false;
    }
  }
  return true;
}

io::CaseOutcome error_outcome(const std::string& reason, const std::string& message) {
  io::CaseOutcome o = io::invalid_outcome({message});
  o.status = "error";
  o.stop_reason = reason;
  return o;
}

// Raises a case's own stop flag when the sweep is interrupted (checked every step), so that
// the case's run stops on SIGINT / SIGTERM while a write failure of that case's run folder
// stops only that case (README, "Sweeps").
class ForwardInterrupt : public RunObserver {
 public:
  ForwardInterrupt(const std::atomic<bool>& interrupt, std::atomic<bool>& case_stop)
      : interrupt_(interrupt), case_stop_(case_stop) {}
  void on_step(const Model&, const State&, const StepReport&) override {
    if (interrupt_.load(std::memory_order_relaxed)) case_stop_.store(true);
  }

 private:
  const std::atomic<bool>& interrupt_;
  std::atomic<bool>& case_stop_;
};

}  // namespace

// Its own scene, model, state and detector. cost_of_transport comes from the run's energy
// ledger (LedgerTotals), as in summary.json.
io::JobOutput run_sweep_case(const io::SweepPlan& plan, const SweepCaseSettings& a, long job,
                             int rank, const std::atomic<bool>& interrupt) {
  const Clock::time_point t0 = Clock::now();
  const long c = job / plan.repeats;
  const int r = static_cast<int>(job % plan.repeats);
  io::JobOutput out;
  out.job = job;
  out.rank = rank;
  io::CaseOutcome o;
  try {
    io::SceneLoad load = io::case_scene(plan, c, r);
    if (!load.ok) {
      o = io::invalid_outcome(load.errors);
    } else {
      const io::Scene& scene = load.scene;
      RunResult res;
      LedgerTotals totals;
      std::string err;
      bool ran = false;
      if (a.keep_runs) {
        char name[64];
        std::snprintf(name, sizeof name, "/runs/case_%06ld_r%d", c, r);
        RunRequest req;
        req.command_line = a.command_line;
        req.out_dir = a.out + name;
        req.detector = a.detector;
        std::atomic<bool> case_stop{interrupt.load()};
        ForwardInterrupt forward(interrupt, case_stop);
        req.extra_observers.push_back(&forward);
        if (make_run_dir(a.out + "/runs", req.out_dir, err)) {
          res = run_to_dir(scene, req, err, &case_stop, &totals);
          ran = true;
        }
      } else {
        Simulation sim(scene, a.detector);
        sim.set_stop_flag(&interrupt);
        sim.run(std::max(0.0, scene.options.run.duration - sim.time()));
        res = sim.finish();
        totals = sim.totals();
        ran = true;
      }
      // Stopped by the sweep's interrupt (not by its own write failure): not a result.
      out.interrupted = ran && res.reason == StopReason::Interrupted;
      if (!err.empty()) {
        o = error_outcome("write_failed", err);
      } else {
        o = io::outcome_of(res);
        o.cost_of_transport = cost_of_transport(scene.model, totals.actuator_energy, o.distance);
      }
    }
  } catch (const std::bad_alloc&) {
    o = error_outcome("exception", "out of memory");
  } catch (const std::exception& e) {
    o = error_outcome("exception", e.what());
  }
  out.cells = io::outcome_cells(o);
  out.wall_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

}  // namespace snake
