// Simulation: the one object a program drives, and the one driver of every run (sim/driver.hpp
// is its loop): `snakesim run` and Python's snakesim.run (sim/run_dir.hpp's run_to_dir), the
// sweep's cases and the Python module step their scenes through it. It owns a scene's model and
// options, the state, the obstacle detector and the step's workspace; step k ends at
// t_0 + (k + 1) dt, with the stop checks of engine/runner.hpp and the energy ledger always on. So
// the state after k steps is bit for bit the state the command line writes at that time, and
// summary() / contacts() are summary.json's and contacts.csv's numbers. RunObservers (the
// writers, a frame recorder, a progress bar) plug in with add_observer; a stop flag (a signal
// handler's) ends a run cleanly. The implementation is private (pimpl): this header pulls in
// only the scene, result and controller types. Used by the Python module (python/) and by C++
// programs that link snakesim::snakesim (examples/cpp/).
#pragma once

#include <Eigen/Core>
#include <atomic>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "engine/controller.hpp"
#include "engine/run.hpp"
#include "engine/run_ledger.hpp"
#include "engine/state.hpp"
#include "output/contact_row.hpp"
#include "scene/scene.hpp"

namespace snake {

/// The scene's bad input as an exception: what() is every line `snakesim validate` prints,
/// joined by newlines.
class SceneError : public std::runtime_error {
 public:
  explicit SceneError(const std::vector<std::string>& errors);
  const std::vector<std::string>& errors() const { return errors_; }

 private:
  std::vector<std::string> errors_;
};

/// A scene override: a dotted KEY.PATH and a VALUE parsed as JSON, else taken as a string
/// (`--set KEY.PATH=VALUE`).
using SceneSet = std::pair<std::string, std::string>;

/// Loads and validates a scene file with the overrides applied first; throws SceneError with
/// the validator's messages. The loader's warnings go to `warnings` when given. An override's
/// problem is named `label` KEY.PATH (Python's load_scene: "overrides.").
io::Scene load_scene_or_throw(const std::string& path, const std::vector<SceneSet>& overrides = {},
                              std::vector<std::string>* warnings = nullptr,
                              const std::string& label = "--set ");

/// Thrown by a Simulation call that would change it while another call is using it: a second
/// thread's step()/run(), or a step() from inside the controller's command().
class SimulationBusy : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Simulation {
 public:
  /// Everything that decides the steps after it (README, "Python": save and restore): the
  /// state, the previous step's impulses (the warm start of the next solve), the step grid, the
  /// stop counters, the ledger, the run's statistics and the held joint references. Not the
  /// controller plugged in (set_controller): it is the caller's, with its own state. Cheap to
  /// copy (shared, immutable).
  class Snapshot {
   public:
    double time() const;  // t [s]
    long steps() const;   // steps taken

   private:
    friend class Simulation;
    struct Data;
    std::shared_ptr<const Data> d_;
  };

  /// `detector`: "auto" (the default of `snakesim run`), "fcl" (FCL's broad phase) or "brute"
  /// (every link-obstacle pair of analytic cylinders and boxes), as `snakesim run --detector`
  /// (sim/detector.hpp: the same contacts whichever is taken; a scene with terrain uses FCL
  /// whatever is asked, and mesh obstacles throw std::invalid_argument under "brute").
  explicit Simulation(io::Scene scene, const std::string& detector = "auto");
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  const Model& model() const;
  const Options& options() const;
  const io::Scene& scene() const;
  const State& state() const;
  double time() const;
  /// Links n of the snake (link 0 the tail, n - 1 the head).
  int links() const;
  /// The time step dt [s].
  double dt() const;
  /// The end of the next full step, t_0 + (k + 1) dt [s].
  double next_step_end() const;
  /// The midpoint t_A + dt/2 of the next full step, where controllers and gaits are evaluated [s].
  double next_midpoint() const;
  long steps() const;

  /// Advances up to n steps, each to the next t_0 + (k + 1) dt. Returns false when the run went
  /// wrong (NaN, joint gap, penetration, unconverged steps in a row: the checks of run()); the
  /// state is then the last good one, summary() says why, and further calls do nothing and
  /// return false.
  bool step(long n = 1);
  /// As `snakesim run --duration`: up to time() + duration, the steps ending at
  /// t_0 + (k + 1) dt and the last one at time() + duration when that falls between two
  /// (ceil(duration / dt) steps from a step end). The next step() ends on t_0 + (k + 1) dt again.
  /// duration must be finite and >= 0 (std::invalid_argument otherwise).
  bool run(double duration);
  bool stopped() const;

  /// Subscribes an observer (not owned; engine/run.hpp) from now on: its on_start and its
  /// sample at the current state at once, then every step's calls, until finish(). Events are
  /// tracked from the first observer on.
  void add_observer(RunObserver* observer);
  /// Ends the run for the observers: a last sample at time() for each that has not had one
  /// there, on_finish, and they are detached. Returns summary().
  RunResult finish();
  /// When set (e.g. by a signal handler), the run stops before its next step with
  /// StopReason::Interrupted, and a solve under way ends at once. Not owned; nullptr: none.
  void set_stop_flag(const std::atomic<bool>* stop);
  /// Whether every step's ledger lists its contacts for the observers that read them
  /// (contacts.csv's writer); default true. False saves that work when no observer reads the
  /// list (snakesim run without contacts.csv); contacts() works either way.
  void set_ledger_contacts(bool on);

  /// A poll asked between steps, at most every `interval` seconds of wall time: returning true
  /// ends the current step() or run() after the step just completed (interrupted() is then true
  /// until the next call). The Python module polls for Ctrl-C this way. Empty: no polling.
  void set_poll(std::function<bool()> poll, double interval = 0.002);
  bool interrupted() const;

  /// The state now; restore(save()) then step() repeats the steps taken after save() bit for
  /// bit (with the same controller input). restore() throws std::invalid_argument for a
  /// snapshot of a simulation with another link count or dt.
  Snapshot save() const;
  void restore(const Snapshot& snap);
  /// Replaces q (7n: r_G, Euler parameters per link; each p normalised) and u (6n) and, when
  /// `t` is given, the time (the step grid then restarts there: steps end at t + k dt). Clears
  /// the warm starts, the stop (stopped() false) and re-bases the energy ledger on the new
  /// state. Throws std::invalid_argument for a wrong size or a non-finite value.
  void set_state(const Eigen::VectorXd& q, const Eigen::VectorXd& u, const double* t = nullptr);
  /// Back to the scene's start (t_0, the start pose, no steps, fresh statistics); the
  /// controller and held references stay plugged in.
  void reset();
  /// True while a step() or run() is under way (from `user()`'s thread).
  bool busy() const;
  std::thread::id user() const;

  /// Centre of gravity of the snake [m].
  Vec3 cg() const;
  /// Cardan angles of the n-1 joints (eq. 53): row j = (alpha_h, alpha_v) of joint j [rad].
  Eigen::MatrixX2d joint_angles() const;
  /// The active contacts of the last step, as contacts.csv writes them for an interval of that
  /// one step (by contact key: ground contacts first); empty before the first step.
  std::vector<io::ContactRow> contacts() const;
  /// Plugs a controller (not owned; it must outlive its use) in place of the scene's gait from
  /// the next step on (engine/controller.hpp); nullptr restores the gait.
  void set_controller(Controller* controller);
  /// Joint references for every following step, replacing the gait: n-1 values each [rad],
  /// tracked unchanged by the PD law (61)-(62) (no reference rate). The built-in gaits are
  /// evaluated at each step's midpoint t + dt/2. Throws std::invalid_argument
  /// ("alpha_h: expected 10 values, got 3") on a wrong size.
  void set_joint_reference(const double* alpha_h, long n_h, const double* alpha_v, long n_v);

  /// The last step's contact forces (Lambda / dt, for display: what --frames draws); empty
  /// before the first step.
  const std::vector<ContactForce>& forces() const;
  /// The last step's report (joint commands and torques included).
  const StepReport& last_report() const;
  /// The run so far, as summary.json reports it (steps, residuals, penetration, CG, ...).
  RunResult summary() const;
  /// The energy ledger and propulsion totals so far (summary.json's energy and propulsion).
  const LedgerTotals& totals() const;
  /// summary.json's text for the run so far (io::run_summary: the same fields as the command
  /// line's, command_line "").
  std::string summary_json() const;

 private:
  struct Impl;  // sim/simulation.cpp
  class Busy;   // marks the simulation in use for a call; throws SimulationBusy if it is
  std::unique_ptr<Impl> impl_;
};

}  // namespace snake
