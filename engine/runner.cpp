#include "engine/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <new>
#include <string>

#include "engine/events.hpp"
#include "engine/kinematics.hpp"
#include "engine/ledger.hpp"
#include "engine/stepper.hpp"

namespace snake {

void interpolate(const Model& model, const State& a, const State& b, double alpha, State& out) {
  out.t = a.t + alpha * (b.t - a.t);
  out.q = (1.0 - alpha) * a.q + alpha * b.q;
  out.u = (1.0 - alpha) * a.u + alpha * b.u;
  normalize_quaternions(model, out.q);
}

namespace {

struct Schedule {
  RunObserver* obs = nullptr;
  double rate = 0.0;
  long next = 0;         // index of the next sample
  double last_t = -1.0;  // time of the last sample emitted
};

std::string fmt_time(double t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g s", t);
  return buf;
}

void stop_non_finite(double t_E, RunResult& res) {
  res.reason = StopReason::NonFinite;
  res.message = "non-finite state (NaN or infinity) in the step ending at t = " + fmt_time(t_E);
}

void tally_step(const StepReport& rep, double t_E, RunTally& tally, RunResult& res) {
  ++res.steps;
  tally.iter_sum += rep.iterations;
  res.max_iterations = std::max(res.max_iterations, rep.iterations);
  if (rep.residual > res.max_residual) {
    res.max_residual = rep.residual;
    res.max_residual_t = t_E;
  }
  res.max_joint_gap = std::max(res.max_joint_gap, rep.joint_gap);
  if (std::isfinite(rep.min_gap)) res.max_penetration = std::max(res.max_penetration, -rep.min_gap);
  if (rep.used_fallback) ++res.fallback_steps;
  if (!rep.converged) {
    ++res.unconverged_steps;
    ++tally.unconverged_run;
    res.longest_unconverged_run = std::max(res.longest_unconverged_run, tally.unconverged_run);
  } else {
    tally.unconverged_run = 0;
  }
}

}  // namespace

bool advance_step(const Model& model, const Options& opt, double t_E, ObstacleDetector* detector,
                  State& state, State& prev, Workspace& ws, StepReport& rep, RunTally& tally,
                  RunResult& res, const StepHooks& hooks) {
  using clock = std::chrono::steady_clock;
  const double t_A = state.t;
  prev.t = state.t;
  prev.q = state.q;
  prev.u = state.u;
  const auto step0 = clock::now();
  step(model, opt, t_E - t_A, detector, state, ws, rep, hooks);
  res.step_seconds += std::chrono::duration<double>(clock::now() - step0).count();
  if (rep.contact_limit_link >= 0) {
    state = prev;  // the step stopped before it changed anything
    res.reason = StopReason::ContactLimit;
    res.message = "link " + std::to_string(rep.contact_limit_link + 1) + " has " +
                  std::to_string(rep.contact_limit_count) +
                  " contacts in the step ending at t = " + fmt_time(t_E) +
                  ", more than the limit of " + std::to_string(kMaxContactsPerLink) +
                  " contacts on one link";
    return false;
  }
  state.t = t_E;
  rep.t = t_E;
  if (!state.q.allFinite() || !state.u.allFinite()) {
    // Keep the last good state: everything written so far stays valid.
    state = prev;
    stop_non_finite(t_E, res);
    return false;
  }
  tally_step(rep, t_E, tally, res);
  return true;
}

bool keep_going(const Options& opt, const StepReport& rep, double t_E, const RunTally& tally,
                RunResult& res) {
  if (tally.unconverged_run >= opt.stop_unconverged_steps) {
    res.reason = StopReason::Unconverged;
    res.message = "solver did not converge for " + std::to_string(tally.unconverged_run) +
                  " steps in a row (residual " + std::to_string(rep.residual) +
                  " N s at t = " + fmt_time(t_E) + ")";
    return false;
  }
  if (rep.joint_gap > opt.stop_joint_gap) {
    res.reason = StopReason::JointGap;
    res.message = "joint gap " + std::to_string(rep.joint_gap) + " m exceeds " +
                  std::to_string(opt.stop_joint_gap) + " m at t = " + fmt_time(t_E);
    return false;
  }
  if (std::isfinite(rep.min_gap) && -rep.min_gap > opt.stop_penetration) {
    res.reason = StopReason::Penetration;
    res.message = "penetration " + std::to_string(-rep.min_gap) + " m exceeds " +
                  std::to_string(opt.stop_penetration) + " m at t = " + fmt_time(t_E);
    return false;
  }
  return true;
}

RunResult run(const Model& model, const Options& opt, State& state, ObstacleDetector* detector,
              const std::vector<RunObserver*>& observers, const std::atomic<bool>* interrupt,
              Controller* controller) {
  using clock = std::chrono::steady_clock;
  const auto wall0 = clock::now();
  RunResult res;
  res.cg_start = center_of_gravity(model, state.q);
  Workspace ws(model);
  const StepHooks hooks{controller};
  ws.scratch.solver.set_stop_flag(
      interrupt);  // a long solve ends at once too (SIGINT in a fallback)
  EventTracker tracker(model);
  std::vector<Event> events;
  events.reserve(256);
  const std::vector<ContactForce> no_forces;

  std::vector<Schedule> sched;
  std::vector<RunObserver*> ledger_obs;
  StepLedger ledger(model);
  for (RunObserver* o : observers) {
    if (o->wants_ledger()) ledger_obs.push_back(o);
    o->on_start(model, opt, state);
    if (o->sample_rate() > 0.0) sched.push_back({o, o->sample_rate(), 0, -1.0});
  }
  const double t0 = state.t;
  const double t_end = opt.duration;
  const double eps_t = 1e-9 * opt.dt;
  for (Schedule& s : sched) {  // the sample at the start
    s.obs->on_sample(model, state, no_forces);
    s.last_t = state.t;
    s.next = 1;
  }

  State prev = state, interp = state;
  long k = 0;
  RunTally tally;
  StepReport rep;
  const long n_steps = static_cast<long>(std::ceil((t_end - t0) / opt.dt - 1e-9));
  for (k = 0; k < n_steps; ++k) {
    if (interrupt && interrupt->load()) {
      res.reason = StopReason::Interrupted;
      res.message = "interrupted at t = " + fmt_time(state.t);
      break;
    }
    const double t_A = state.t;
    const double t_E = std::min(t0 + (k + 1) * opt.dt, t_end);
    bool stepped = false;  // the state is q_E (else still q_A when a step throws)
    try {
      if (!advance_step(model, opt, t_E, detector, state, prev, ws, rep, tally, res, hooks)) break;
      stepped = true;
      for (RunObserver* o : observers) o->on_step(model, state, rep);
      if (!ledger_obs.empty()) {
        step_ledger(model, opt, ws.out, t_A, t_E - t_A, ledger);
        for (RunObserver* o : ledger_obs) o->on_ledger(model, state, ledger);
      }

      events.clear();
      tracker.update(model, opt, ws.out, t_E, events);
      for (const Event& e : events)
        for (RunObserver* o : observers) o->on_event(e);

      for (Schedule& s : sched) {
        for (;;) {
          double ts = s.next / s.rate;
          if (ts > t_E + eps_t) break;
          if (std::abs(ts - t_E) <= eps_t) {
            s.obs->on_sample(model, state, ws.out.forces);
            s.last_t = t_E;
          } else {
            interpolate(model, prev, state, (ts - t_A) / (t_E - t_A), interp);
            interp.t = ts;
            s.obs->on_sample(model, interp, ws.out.forces);
            s.last_t = ts;
          }
          ++s.next;
        }
      }
    } catch (const std::bad_alloc&) {
      // Out of memory in a step, an observer or a sample (a workspace that had to grow, the
      // detector, a writer): the run ends like any other stop, so the observers keep what they
      // wrote and the caller writes the summary.
      if (!stepped) state = prev;
      res.reason = StopReason::OutOfMemory;
      res.message = "out of memory in the step ending at t = " + fmt_time(t_E);
      break;
    }

    if (!keep_going(opt, rep, t_E, tally, res)) break;
  }
  // A sample at the final time for every observer that has not had one there.
  for (Schedule& s : sched)
    if (s.last_t < state.t - eps_t) s.obs->on_sample(model, state, ws.out.forces);

  res.t_end = state.t;
  res.mean_iterations = res.steps > 0 ? tally.iter_sum / res.steps : 0.0;
  res.cg_end = center_of_gravity(model, state.q);
  res.wall_seconds = std::chrono::duration<double>(clock::now() - wall0).count();
  for (RunObserver* o : observers) o->on_finish(model, state, res);
  return res;
}

}  // namespace snake
