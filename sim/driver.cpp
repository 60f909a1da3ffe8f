#include "sim/driver.hpp"

#include <algorithm>
#include <cmath>
#include <new>
#include <utility>

#include "engine/kinematics.hpp"
#include "engine/stepper.hpp"

namespace snake {

Driver::Driver(const Model& model_, const Options& opt_, ObstacleDetector* detector_,
               const State& start)
    : model(model_),
      opt(opt_),
      detector(detector_),
      state(start),
      prev(start),
      ws(std::make_unique<Workspace>(model_)),
      ledger(model_),
      tracker_(model_),
      interp_(start) {
  events_.reserve(256);
  begin_run();
}

Driver::~Driver() = default;

void Driver::set_controller(Controller* controller) { controller_ = controller; }
Controller* Driver::controller() const { return controller_; }

void Driver::set_stop_flag(const std::atomic<bool>* stop) {
  stop_ = stop;
  ws->scratch.solver.set_stop_flag(stop);  // a long solve ends at once too (SIGINT in a fallback)
}

void Driver::set_poll(std::function<bool()> poll, double interval) {
  poll_ = std::move(poll);
  poll_interval_ = interval;
}

void clear_warm_starts(WarmStartStore& w) {
  w.Lambda_prev.setZero();
  std::fill(w.Lambda_prev_step.begin(), w.Lambda_prev_step.end(), -1L);
  w.warm.clear();
  w.warm_next.clear();
}

void Driver::restart(const State& start) {
  state = start;
  prev = start;
  clear_warm_starts(ws->warm);
  ws->warm.step_count = 0;
  begin_run();
}

void Driver::begin_run() {
  t0 = state.t;
  grid = 0;
  report = StepReport();
  result = RunResult();
  result.cg_start = result.cg_end = center_of_gravity(model, state.q);
  result.t_end = t0;
  tally = RunTally();
  ledger = StepLedger(model);
  totals = LedgerTotals();
  totals.on_start(model, opt, state);
  stopped = false;
  interrupted = false;
}

void Driver::add_observer(RunObserver* o) {
  if (observers_.empty()) tracker_ = EventTracker(model);
  observers_.push_back(o);
  if (o->wants_ledger()) ledger_observers_.push_back(o);
  o->on_start(model, opt, state);
  const double rate = o->sample_rate();
  if (rate > 0.0) {
    // The sample at the current state, then k / rate for the k after it.
    const std::vector<ContactForce> no_forces;
    o->on_sample(model, state, result.steps > 0 ? ws->out.forces : no_forces);
    schedule_.push_back(
        {o, rate, static_cast<long>(std::floor(state.t * rate + 1e-9)) + 1, state.t});
  }
}

RunResult Driver::finish() {
  const double eps_t = 1e-9 * opt.step.dt;
  // Out of memory in a last sample or an on_finish ends the run as out of memory like one in a
  // step, and every observer still finishes (a writer commits its complete rows in on_finish:
  // thrown through, the uncommitted files would be removed).
  const auto out_of_memory = [&] {
    if (result.reason != StopReason::OutOfMemory)
      stop_run(StopReason::OutOfMemory, state.t, result);
    stopped = true;
  };
  // A sample at the final time for every observer that has not had one there.
  for (Schedule& s : schedule_) {
    try {
      if (s.last_t < state.t - eps_t) s.obs->on_sample(model, state, ws->out.forces);
    } catch (const std::bad_alloc&) {
      out_of_memory();
    }
  }
  RunResult res = summary();
  for (RunObserver* o : observers_) {
    try {
      o->on_finish(model, state, res);
    } catch (const std::bad_alloc&) {  // the later observers and the caller see it
      out_of_memory();
      res = summary();
    }
  }
  observers_.clear();
  ledger_observers_.clear();
  schedule_.clear();
  return res;
}

RunResult Driver::summary() const {
  RunResult r = result;
  r.t_end = state.t;
  r.cg_end = center_of_gravity(model, state.q);
  r.mean_iterations = r.steps > 0 ? tally.iter_sum / static_cast<double>(r.steps) : 0.0;
  return r;
}

bool Driver::may_step() {
  if (stopped) return false;
  if (stop_ && stop_->load()) {
    stop_run(StopReason::Interrupted, state.t, result);
    stopped = true;
    return false;
  }
  return true;
}

// The observers of the step [t_A, t_E] just taken: on_step, the ledger, the events, the samples
// that fall into it.
void Driver::observe(double t_A, double t_E) {
  for (RunObserver* o : observers_) o->on_step(model, state, report);
  for (RunObserver* o : ledger_observers_) o->on_ledger(model, state, ledger);
  events_.clear();
  tracker_.update(model, opt.run, ws->out, t_E, events_);
  for (const Event& e : events_)
    for (RunObserver* o : observers_) o->on_event(e);
  const double eps_t = 1e-9 * opt.step.dt;
  for (Schedule& s : schedule_) {
    for (;;) {
      const double ts = static_cast<double>(s.next) / s.rate;
      if (ts > t_E + eps_t) break;
      if (std::abs(ts - t_E) <= eps_t) {
        s.obs->on_sample(model, state, ws->out.forces);
        s.last_t = t_E;
      } else {
        interpolate(model, prev, state, (ts - t_A) / (t_E - t_A), interp_);
        interp_.t = ts;
        s.obs->on_sample(model, interp_, ws->out.forces);
        s.last_t = ts;
      }
      ++s.next;
    }
  }
}

// One step to t_E with the run's bookkeeping (engine/runner.hpp), its ledger and observers, and
// the stop checks.
bool Driver::advance(double t_E) {
  const double t_A = state.t;
  const double grid_end = next_step_end();
  bool stepped = false;  // the state is q_E (else still q_A when a step throws)
  try {
    if (!advance_step(model, opt.step, t_E, detector, state, prev, *ws, report, tally, result,
                      StepHooks{controller_})) {
      stopped = true;
      return false;
    }
    stepped = true;
    if (std::abs(t_E - grid_end) <= 1e-9 * opt.step.dt) ++grid;
    step_ledger(model, opt.run, ws->out, t_A, t_E - t_A, ledger, ledger_contacts);
    totals.on_ledger(model, state, ledger);
    if (!observers_.empty()) observe(t_A, t_E);
  } catch (const std::bad_alloc&) {
    // Out of memory in a step, an observer or a sample (a workspace that had to grow, the
    // detector, a writer): the run ends like any other stop, so the observers keep what they
    // wrote and the caller writes the summary.
    if (!stepped) state = prev;
    stop_run(StopReason::OutOfMemory, t_E, result);
    stopped = true;
    return false;
  } catch (...) {  // the controller threw (a Python exception): back to the step's start
    if (!stepped) state = prev;
    throw;
  }
  if (!keep_going(opt.run, report, t_E, tally, result)) {
    stopped = true;
    return false;
  }
  return true;
}

bool Driver::poll_says_stop() {
  if (!poll_) return false;
  const auto now = std::chrono::steady_clock::now();
  if (std::chrono::duration<double>(now - poll_last_).count() < poll_interval_) return false;
  poll_last_ = now;
  return poll_();
}

namespace {

// Adds the wall time of a call to wall_seconds however it ends (a controller may throw).
struct WallClock {
  double& total;
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now();
  ~WallClock() {
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
};

}  // namespace

bool Driver::steps(long n) {
  interrupted = false;
  if (stopped) return false;
  const WallClock wall{result.wall_seconds};
  poll_last_ = wall.t0;
  for (long k = 0; k < n && may_step() && advance(next_step_end()); ++k) {
    if (poll_says_stop()) {
      interrupted = k + 1 < n;
      break;
    }
  }
  return !stopped;
}

bool Driver::run_until(double t_end) {
  interrupted = false;
  if (stopped) return false;
  const WallClock wall{result.wall_seconds};
  poll_last_ = wall.t0;
  // Steps ending at t_0 + (k + 1) dt, the last one cut to t_end.
  const double eps_t = 1e-9 * opt.step.dt;
  while (state.t < t_end - eps_t && may_step() && advance(std::min(next_step_end(), t_end))) {
    if (poll_says_stop()) {
      interrupted = state.t < t_end - eps_t;
      break;
    }
  }
  return !stopped;
}

RunResult run(const Model& model, const Options& opt, State& state, ObstacleDetector* detector,
              const std::vector<RunObserver*>& observers, const std::atomic<bool>* interrupt,
              Controller* controller) {
  Driver d(model, opt, detector, state);
  d.set_controller(controller);
  d.set_stop_flag(interrupt);
  for (RunObserver* o : observers) d.add_observer(o);
  d.run_until(opt.run.duration);
  state = d.state;
  return d.finish();
}

}  // namespace snake
