// The pieces of a run that belong to the engine: one step with its bookkeeping (advance_step),
// the stop checks (keep_going) and the interpolation between step ends. The loop that calls
// them, with the observers and their sample schedule, is the driver's (sim/driver.hpp).
#pragma once

#include "engine/contact.hpp"
#include "engine/controller.hpp"
#include "engine/model.hpp"
#include "engine/options.hpp"
#include "engine/run.hpp"
#include "engine/state.hpp"

namespace snake {

/// The run's bookkeeping of one step (sim/driver.hpp keeps one per run).
struct RunTally {
  long unconverged_run = 0;  // unconverged steps in a row so far
  double iter_sum = 0.0;     // Newton iterations summed over the steps
};
struct Workspace;  // engine/stepper.hpp
struct StepHooks;
/// One step of a run from state.t to t_E: `prev` keeps the start, the Moreau step (its time
/// added to res.step_seconds), then state.t = rep.t = t_E. A non-finite result is replaced by
/// `prev` (the last good state) and res.reason / res.message say so: false. A finite one is
/// counted in res (steps, iterations, residual, gaps, penetration, fallback and unconverged
/// steps): true. `hooks`: step()'s (engine/stepper.hpp).
bool advance_step(const Model& model, const StepOptions& opt, double t_E,
                  ObstacleDetector* detector, State& state, State& prev, Workspace& ws,
                  StepReport& rep, RunTally& tally, RunResult& res, const StepHooks& hooks);
/// The stop checks after a counted step: false, with res.reason and res.message set, when the
/// run must stop (RunOptions::stop_unconverged_steps in a row, stop_joint_gap, stop_penetration).
bool keep_going(const RunOptions& opt, const StepReport& rep, double t_E, const RunTally& tally,
                RunResult& res);

/// The state between two step ends at fraction alpha in [0, 1] (positions and velocities
/// linear, Euler parameters normalised linear).
void interpolate(const Model& model, const State& a, const State& b, double alpha, State& out);

/// Ends a run for `reason` Interrupted (before the step starting at t) or OutOfMemory (in the
/// step ending at t): res.reason and res.message.
void stop_run(StopReason reason, double t, RunResult& res);

}  // namespace snake
