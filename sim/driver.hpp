// The run's driver: the one loop that steps the Moreau scheme (engine/runner.hpp's pieces:
// advance_step, keep_going) on the step grid t_0 + (k + 1) dt, keeps the run's statistics and
// the energy ledger (LedgerTotals, always on: summary.json's energy and propulsion), and feeds
// RunObservers (engine/run.hpp) on the way: every step, the step ledger, the physical events,
// and the samples at k / rate of each observer (states between step ends interpolated, so a
// sample shows exactly its time stamp), the last at the final time. It stops, saying why, when
// the state goes bad, on its stop flag (a signal, a failed write) or on its poll.
//
// Simulation (sim/simulation.hpp) is built on it, and so is everything that runs a scene:
// `snakesim run` and Python's snakesim.run (run_to_dir, sim/run_dir.hpp), the sweep's cases, the
// Python module's Simulation. run() below is the same driver in one call, for programs and
// tests that hold a Model, Options and State of their own. Not installed.
#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <vector>

#include "engine/contact.hpp"
#include "engine/controller.hpp"
#include "engine/events.hpp"
#include "engine/ledger.hpp"
#include "engine/model.hpp"
#include "engine/options.hpp"
#include "engine/run.hpp"
#include "engine/runner.hpp"
#include "engine/state.hpp"

namespace snake {

struct Workspace;
struct WarmStartStore;

class Driver {
 public:
  /// Steps `model` with `opt` from `start` (its t is t_0, normally 0); `detector` may be null
  /// when there are no obstacles or terrain. The model, options and detector must outlive it.
  Driver(const Model& model, const Options& opt, ObstacleDetector* detector, const State& start);
  ~Driver();
  Driver(const Driver&) = delete;
  Driver& operator=(const Driver&) = delete;

  /// Drives the joints (not owned) instead of the model's gait; nullptr: the gait.
  void set_controller(Controller* controller);
  Controller* controller() const;
  /// When set, the run ends before the next step with StopReason::Interrupted (a long solve
  /// ends at once too). Not owned; nullptr: none.
  void set_stop_flag(const std::atomic<bool>* stop);
  /// Asked between steps at most every `interval` seconds of wall time: true ends the current
  /// steps()/run_until() after the step just completed (interrupted is then true; the run can
  /// go on). Empty: no polling.
  void set_poll(std::function<bool()> poll, double interval);

  /// Subscribes an observer (not owned) from now on: its on_start and its sample at the current
  /// state at once, then every step's calls until finish(). The events are tracked from the
  /// first observer on.
  void add_observer(RunObserver* observer);
  /// The end of the run for its observers: a sample at the current time for each that has not
  /// had one there, then on_finish with summary(); the observers are detached. Returns summary().
  RunResult finish();

  /// Up to n steps, each to the next t_0 + (k + 1) dt. False once the run is stopped.
  bool steps(long n);
  /// Steps to t_end: the steps end at t_0 + (k + 1) dt, the last one at t_end when that falls
  /// between two. False once the run is stopped.
  bool run_until(double t_end);

  /// The end of the next full step, t_0 + (k + 1) dt [s].
  double next_step_end() const { return t0 + static_cast<double>(grid + 1) * opt.step.dt; }
  /// The run so far, as summary.json reports it (t_end, cg_end and mean_iterations filled in).
  RunResult summary() const;
  /// Back to `start` with a fresh run (no steps, statistics, warm starts or ledger); the
  /// controller, stop flag, poll and observers stay.
  void restart(const State& start);

  // The driver's state, read and written by Simulation (save, restore, set_state).
  const Model& model;
  const Options& opt;
  ObstacleDetector* const detector;
  State state, prev;  // now, and the start of the last step
  std::unique_ptr<Workspace> ws;
  StepReport report;  // the last step's
  RunResult result;   // the run so far (summary() completes it)
  RunTally tally;
  StepLedger ledger;  // the last step's
  LedgerTotals totals;
  double t0 = 0.0;
  long grid = 0;  // full steps taken: the next one ends at t_0 + (grid + 1) dt
  bool stopped = false;
  bool interrupted = false;  // the last steps()/run_until() ended on the poll
  // The step ledger lists the step's contacts (ContactImpulse: contacts.csv, a Python
  // Simulation's contacts()); false: only what the totals and energy.csv need.
  bool ledger_contacts = true;

 private:
  Controller* controller_ = nullptr;  // asked at t_M (StepHooks); null: the model's gait
  struct Schedule {
    RunObserver* obs = nullptr;
    double rate = 0.0;
    long next = 0;         // index of the next sample
    double last_t = -1.0;  // time of the last sample emitted
  };
  void begin_run();  // a fresh run from `state`
  bool may_step();   // false (and stopped) when the stop flag is set
  bool advance(double t_E);
  void observe(double t_A, double t_E);
  bool poll_says_stop();

  std::vector<RunObserver*> observers_, ledger_observers_;
  std::vector<Schedule> schedule_;
  EventTracker tracker_;
  std::vector<Event> events_;
  State interp_;
  const std::atomic<bool>* stop_ = nullptr;
  std::function<bool()> poll_;
  double poll_interval_ = 0.002;                     // [s]
  std::chrono::steady_clock::time_point poll_last_;  // last poll
};

/// Forgets the impulses kept for the next step's warm start (a new state or a restart).
void clear_warm_starts(WarmStartStore& w);

/// The driver in one call: runs from `state` (its t is taken as the start, normally 0) to
/// opt.duration with `observers`, and leaves the final state in `state`. `detector` may be null
/// when there are no obstacles. `interrupt`, if given, ends the run cleanly when set.
/// `controller`, if given, drives the joints instead of the model's gait (engine/controller.hpp).
RunResult run(const Model& model, const Options& opt, State& state, ObstacleDetector* detector,
              const std::vector<RunObserver*>& observers,
              const std::atomic<bool>* interrupt = nullptr, Controller* controller = nullptr);

}  // namespace snake
