// The run loop: steps the Moreau scheme from t = 0 to Options::duration, feeds observers at
// their sample times (states between step ends are interpolated, so a sample shows exactly its
// time stamp), reports physical events, and stops early, saying why, when the state goes bad.
#pragma once

#include <atomic>
#include <vector>

#include "engine/contact.hpp"
#include "engine/controller.hpp"
#include "engine/model.hpp"
#include "engine/options.hpp"
#include "engine/run.hpp"
#include "engine/state.hpp"

namespace snake {

/// Runs from `state` (its t is taken as the start, normally 0) to opt.duration. `detector` may
/// be null when there are no obstacles. `interrupt`, if given, ends the run cleanly when set.
/// `controller`, if given, drives the joints instead of the model's gait (engine/controller.hpp).
RunResult run(const Model& model, const Options& opt, State& state, ObstacleDetector* detector,
              const std::vector<RunObserver*>& observers,
              const std::atomic<bool>* interrupt = nullptr, Controller* controller = nullptr);

/// run()'s bookkeeping of one step, shared with sim/simulation.hpp so that both step and report
/// alike.
struct RunTally {
  long unconverged_run = 0;  // unconverged steps in a row so far
  double iter_sum = 0.0;     // Newton iterations summed over the steps
};
struct Workspace;  // engine/stepper.hpp
struct StepHooks;
/// One step of run() from state.t to t_E: `prev` keeps the start, the Moreau step (its time
/// added to res.step_seconds), then state.t = rep.t = t_E. A non-finite result is replaced by
/// `prev` (the last good state) and res.reason / res.message say so: false. A finite one is
/// counted in res (steps, iterations, residual, gaps, penetration, fallback and unconverged
/// steps): true. `hooks`: step()'s (engine/stepper.hpp).
bool advance_step(const Model& model, const Options& opt, double t_E, ObstacleDetector* detector,
                  State& state, State& prev, Workspace& ws, StepReport& rep, RunTally& tally,
                  RunResult& res, const StepHooks& hooks);
/// The stop checks after a counted step: false, with res.reason and res.message set, when the
/// run must stop (Options::stop_unconverged_steps in a row, stop_joint_gap, stop_penetration).
bool keep_going(const Options& opt, const StepReport& rep, double t_E, const RunTally& tally,
                RunResult& res);

/// The state between two step ends at fraction alpha in [0, 1] (positions and velocities
/// linear, Euler parameters normalised linear).
void interpolate(const Model& model, const State& a, const State& b, double alpha, State& out);

}  // namespace snake
