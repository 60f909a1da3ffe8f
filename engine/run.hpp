// The run: one timeline of integrator steps, observer samples (output rows, frames) and the
// physical events detected on the way. Observers subscribe; the engine knows nothing of files.
#pragma once

#include <string>
#include <vector>

#include "engine/contact.hpp"
#include "engine/controller.hpp"
#include "engine/model.hpp"
#include "engine/options.hpp"
#include "engine/state.hpp"

namespace snake {

/// What one Moreau step did (section VI), for diagnostics.
struct StepReport {
  double t = 0.0;              // time at the end of the step t_E [s]
  bool converged = true;       // residual of (60) below StepOptions::tolerance
  bool used_fallback = false;  // Newton stalled; projected Gauss-Seidel finished the job
  int iterations = 0;          // Newton iterations (+ fallback sweeps)
  int chord_steps = 0;         // of them, chord steps (engine/solver.hpp)
  double residual = 0.0;       // max-norm residual of (60) at the returned impulses [N s]
  int active_ground = 0;       // ground contacts in the active set I
  int active_obstacle = 0;     // obstacle contacts in the active set H
  double min_gap = 0.0;        // smallest gap of any contact at the step end (q_E) [m]
  double joint_gap = 0.0;      // largest |g_J| (translational, norm) at the step end [m]
  // A link with more than kMaxContactsPerLink active contacts (engine/stepper.hpp), 0-based;
  // -1 if none. The step then stopped before its contact problem and left the state as it was.
  int contact_limit_link = -1;
  int contact_limit_count = 0;  // that link's active contacts
  // The n - 1 joint commands of the step's controller, asked at its midpoint (kind says
  // whether references [rad] or torques [N m]), and the joint torques (tau_h, tau_v) applied
  // [N m]; they point into the stepper's workspace and stay valid until its next step.
  Controller::Kind command_kind = Controller::Kind::References;
  const JointCommand* joint_command = nullptr;
  const JointCommand* joint_torque = nullptr;
};

/// Physical events, as written to events.csv.
enum class EventKind { ContactClose, ContactOpen, Stick, Slip, Impact };
const char* event_kind_name(EventKind k);  // "contact_close", ...
/// "ground_front", "ground_rear", "obstacle_J" or "terrain_K" (J, K 1-based).
std::string target_name(int target);
/// Writes target_name(target) into out[0 .. kTargetNameChars) and returns its end.
inline constexpr int kTargetNameChars = 24;
char* write_target_name(char* out, int target);

struct Event {
  double t = 0.0;  // time of the step in which it was detected (t_E) [s]
  EventKind kind = EventKind::ContactClose;
  int link = 0;  // 0-based; written 1-based
  int target = kGroundFront;
};

/// Why a run ended. WriteFailed is never set by the engine: the caller sets it when an output
/// could not be written (it raised the stop flag the run loop polls).
enum class StopReason {
  Completed,
  NonFinite,
  Unconverged,
  JointGap,
  Penetration,
  Interrupted,
  WriteFailed,
  ContactLimit,  // a link had more than kMaxContactsPerLink contacts (engine/stepper.hpp)
  OutOfMemory    // a step could not get memory (std::bad_alloc); the last whole step is kept
};
const char* stop_reason_name(StopReason r);  // "completed", "non_finite_state", ...

struct RunResult {
  StopReason reason = StopReason::Completed;
  std::string message;  // human readable reason when not completed
  long steps = 0;
  double t_end = 0.0;            // [s]
  double wall_seconds = 0.0;     // the run loop, observers included [s]
  double step_seconds = 0.0;     // the physics alone: the sum of the step() calls [s]
  double max_penetration = 0.0;  // largest -g over all step ends (0 if none) [m]
  double max_joint_gap = 0.0;    // largest |g_J| over all step ends [m]
  double max_residual = 0.0;     // largest residual of (60) over all steps [N s]
  double max_residual_t = 0.0;   // end time of the step with that residual [s]
  double mean_iterations = 0.0;
  int max_iterations = 0;
  long unconverged_steps = 0;        // steps whose residual stayed above StepOptions::tolerance
  long longest_unconverged_run = 0;  // most unconverged steps in a row
  long fallback_steps = 0;
  Vec3 cg_start = Vec3::Zero();
  Vec3 cg_end = Vec3::Zero();
};

struct StepLedger;  // engine/ledger.hpp

/// A subscriber to the run's timeline.
class RunObserver {
 public:
  virtual ~RunObserver() = default;
  /// Samples per second wanted by on_sample; 0 for none. Samples fall at t = k / rate,
  /// k = 0, 1, ..., and at the final time; states between step ends are interpolated.
  virtual double sample_rate() const { return 0.0; }
  virtual void on_start(const Model&, const Options&, const State&) {}
  /// `forces` are the contact forces of the step that contains t (empty at t = 0).
  virtual void on_sample(const Model&, const State&, const std::vector<ContactForce>&) {}
  virtual void on_step(const Model&, const State&, const StepReport&) {}
  /// Observers that want the step ledger (engine/ledger.hpp) of every step say so here; the
  /// run computes it only when some observer does.
  virtual bool wants_ledger() const { return false; }
  /// After every step (after on_step, before the samples that fall into the step).
  virtual void on_ledger(const Model&, const State&, const StepLedger&) {}
  virtual void on_event(const Event&) {}
  virtual void on_finish(const Model&, const State&, const RunResult&) {}
};

}  // namespace snake
