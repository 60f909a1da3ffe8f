#include "engine/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "engine/kinematics.hpp"
#include "engine/stepper.hpp"

namespace snake {

void interpolate(const Model& model, const State& a, const State& b, double alpha, State& out) {
  out.t = a.t + alpha * (b.t - a.t);
  out.q = (1.0 - alpha) * a.q + alpha * b.q;
  out.u = (1.0 - alpha) * a.u + alpha * b.u;
  normalize_quaternions(model, out.q);
}

namespace {

std::string fmt_time(double t) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.6g s", t);
  return buf;
}

void stop_non_finite(double t_E, RunResult& res) {
  res.reason = StopReason::NonFinite;
  res.message = "non-finite state (NaN or infinity) in the step ending at t = " + fmt_time(t_E);
}

// Every entry finite (Eigen's allFinite, without its scalar loop of x - x == 0): x * 0 is 0 for
// a finite x and NaN for an infinity or a NaN, and a sum with a NaN in it is NaN.
bool all_finite(const Eigen::VectorXd& x) { return (x.array() * 0.0).sum() == 0.0; }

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

bool advance_step(const Model& model, const StepOptions& opt, double t_E,
                  ObstacleDetector* detector, State& state, State& prev, Workspace& ws,
                  StepReport& rep, RunTally& tally, RunResult& res, const StepHooks& hooks) {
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
  if (!all_finite(state.q) || !all_finite(state.u)) {
    // Keep the last good state: everything written so far stays valid.
    state = prev;
    stop_non_finite(t_E, res);
    return false;
  }
  tally_step(rep, t_E, tally, res);
  return true;
}

bool keep_going(const RunOptions& opt, const StepReport& rep, double t_E, const RunTally& tally,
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

void stop_run(StopReason reason, double t, RunResult& res) {
  res.reason = reason;
  res.message = reason == StopReason::OutOfMemory
                    ? "out of memory in the step ending at t = " + fmt_time(t)
                    : "interrupted at t = " + fmt_time(t);
}

}  // namespace snake
